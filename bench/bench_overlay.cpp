// Method B, the supermesh: the overlay of two 100k-face sphere maps (issue 8's target: <= 3 s,
// reported with its crossing count) against its first step alone, locating one map's vertices in
// the other; and the four-shape set of the thesis by both schedules (the same supermesh).
#include <benchmark/benchmark.h>

#include <cmath>

#include "multimorph/compat/overlay.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

namespace {

// A built-in shape at about `faces` triangles (face count grows with resolution squared).
mm::TriMesh shape_with_faces(const std::string& name, int faces) {
  const int f32 = mm::make_shape(name, {.resolution = 32}).num_faces();
  const int r = std::max(mm::shape_min_resolution(name), static_cast<int>(std::lround(32 * std::sqrt(faces / double(f32)))));
  return mm::make_shape(name, {.resolution = r});
}

mm::MappedShapes mapped(const mm::TriMesh& m) { return {m.triangles, mm::sphere_map(m).directions, {m.positions}}; }

const std::vector<mm::MappedShapes>& two_100k_maps() {
  static const std::vector<mm::MappedShapes> maps = {mapped(shape_with_faces("bowling_pin", 100000)),
                                                     mapped(shape_with_faces("capsule", 100000))};
  return maps;
}

// Yardstick: locate every vertex of the second map in the first (an Embree scene and 50k rays).
void BM_LocateVertices100k(benchmark::State& state) {
  const auto& maps = two_100k_maps();
  for (auto _ : state) {
    const mm::SphereLocator locator(maps[0].triangles, maps[0].directions);
    benchmark::DoNotOptimize(locator.locate(maps[1].directions));
  }
  state.counters["points"] = static_cast<double>(maps[1].directions.size());
}
BENCHMARK(BM_LocateVertices100k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Overlay2x100k(benchmark::State& state) {
  const auto& maps = two_100k_maps();
  mm::OverlayStats stats;
  size_t vertices = 0;
  for (auto _ : state) {
    const mm::MappedShapes s = mm::overlay(maps, mm::OverlaySchedule::direct, &stats);
    vertices = s.directions.size();
  }
  state.counters["map_faces"] = static_cast<double>(maps[0].triangles.size() + maps[1].triangles.size()) / 2;
  state.counters["crossings"] = stats.crossings;
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_Overlay2x100k)->Unit(benchmark::kMillisecond)->UseRealTime();

// The thesis's set: cube, cylinder, cone, bowling pin (REFERENCE §8) at resolution 32.
void BM_OverlayFourShapes(benchmark::State& state) {
  static const std::vector<mm::MappedShapes> maps = [] {
    std::vector<mm::MappedShapes> m;
    for (const char* name : {"cube", "cylinder", "cone", "bowling_pin"}) m.push_back(mapped(mm::make_shape(name, {.resolution = 32})));
    return m;
  }();
  const auto schedule = state.range(0) ? mm::OverlaySchedule::pairwise : mm::OverlaySchedule::direct;
  mm::OverlayStats stats;
  size_t vertices = 0, input_vertices = 0;
  for (const auto& m : maps) input_vertices += m.directions.size();
  for (auto _ : state) vertices = mm::overlay(maps, schedule, &stats).directions.size();
  state.SetLabel(state.range(0) ? "pairwise" : "direct");
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["blow_up"] = static_cast<double>(vertices) / static_cast<double>(input_vertices);
  state.counters["crossings"] = stats.crossings;
}
BENCHMARK(BM_OverlayFourShapes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
