// Compatible remeshing: point location throughput against reading the same points from memory,
// and the whole `compat` pipeline on four 100k-face inputs onto a 100k-vertex grid.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

namespace {

// A built-in shape at about `faces` triangles (face count grows with resolution squared).
mm::TriMesh shape_with_faces(const std::string& name, int faces) {
  const int f32 = mm::make_shape(name, {.resolution = 32}).num_faces();
  const int r =
      std::max(mm::shape_min_resolution(name), static_cast<int>(std::lround(32 * std::sqrt(faces / double(f32)))));
  return mm::make_shape(name, {.resolution = r});
}

std::vector<mm::Vec3> random_directions(size_t n) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::vector<mm::Vec3> d(n);
  for (auto& v : d) v = mm::Vec3(g(rng), g(rng), g(rng)).normalized();
  return d;
}

const std::vector<mm::Vec3>& million_points() {
  static const auto points = random_directions(1'000'000);
  return points;
}

// Yardstick: touch every point once (a sum), the cost of reading them from memory.
void BM_ReadPoints(benchmark::State& state) {
  const auto& pts = million_points();
  for (auto _ : state) {
    mm::Vec3 sum = mm::Vec3::Zero();
    for (const auto& p : pts) sum += p;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * pts.size());
}
BENCHMARK(BM_ReadPoints)->Unit(benchmark::kMillisecond);

// Locating 1M points in the sphere map of a 100k-face bowling pin (a distorted, real map).
void BM_Locate1MPoints(benchmark::State& state) {
  static const mm::TriMesh pin = shape_with_faces("bowling_pin", 100000);
  static const mm::SphereMap map = mm::sphere_map(pin);
  static const mm::SphereLocator locator(pin.triangles, map.directions);
  const auto& pts = million_points();
  for (auto _ : state) benchmark::DoNotOptimize(locator.locate(pts));
  state.SetItemsProcessed(state.iterations() * pts.size());
  state.counters["map_faces"] = pin.num_faces();
}
BENCHMARK(BM_Locate1MPoints)->Unit(benchmark::kMillisecond)->UseRealTime();

// The target: 4 inputs of 100k faces onto a 100k-vertex grid, sphere maps included, <= 10 s.
void BM_Compat4x100k(benchmark::State& state) {
  static const std::vector<mm::TriMesh> inputs = {shape_with_faces("sphere", 100000), shape_with_faces("cube", 100000),
                                                  shape_with_faces("cylinder", 100000),
                                                  shape_with_faces("bowling_pin", 100000)};
  mm::CompatOptions options;
  options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec("octa:316"),  // 99,858 vertices
                                     .crease_angle_deg = state.range(2) == 0 ? 0.0 : 30.0,
                                     // a uniform grid: the repair's moves may not leave the surface
                                     .repair_folds = state.range(1) != 0};
  options.measure = state.range(0) != 0;
  mm::CompatResult result;
  for (auto _ : state) {
    result = mm::make_compatible(inputs, {"sphere", "cube", "cylinder", "bowling_pin"}, options);
    benchmark::DoNotOptimize(result);
  }
  int faces = 0;
  for (const auto& m : inputs) faces += m.num_faces();
  state.counters["input_faces"] = faces;
  // Where the time goes (seconds, summed over the inputs): registration and method A's moves
  // through the correspondence.
  for (const auto& [counter, stage] :
       {std::pair{"registration_s", "registration"}, std::pair{"follow_s", "follow reference"},
        std::pair{"meet_s", "meet the others"}}) {
    double seconds = 0;
    for (const mm::CompatInputReport& in : result.report.inputs)
      for (const auto& [name, s] : in.stage_seconds)
        if (name == stage) seconds += s;
    state.counters[counter] = seconds;
  }
}
BENCHMARK(BM_Compat4x100k)
    ->Args({0, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->ArgNames({"measure", "fold_repair", "creases"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
