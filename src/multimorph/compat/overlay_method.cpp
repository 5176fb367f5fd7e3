// Method B of make_compatible: the supermesh of all maps (detail/methods.h).
#include <tbb/parallel_for.h>

#include "multimorph/compat/detail/methods.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/stopwatch.h"

namespace mm::detail {
namespace {

// The supermesh vertex at each landmark direction: every map has its landmark vertex there, so the
// supermesh has a vertex exactly there (the nearest one, should it not).
std::vector<int> vertices_at(const std::vector<Vec3>& directions, const std::vector<Vec3>& landmarks) {
  std::vector<int> out;
  for (const Vec3& l : landmarks) {
    int nearest = 0;
    for (int v = 1; v < static_cast<int>(directions.size()); ++v)
      if ((directions[v] - l).squaredNorm() < (directions[nearest] - l).squaredNorm()) nearest = v;
    out.push_back(nearest);
  }
  return out;
}

// Compatible simplification of a supermesh with its map, the landmarks' vertices kept. The default
// options are the exact clean-up: collapses that change no shape (regions flat in every shape,
// coincident vertices and zero-area cells where the maps were degenerate).
SimplifyReport simplify_supermesh(MappedShapes& m, SimplifyOptions options, const std::vector<Vec3>& landmarks) {
  options.keep.assign(m.directions.size(), 0);
  for (int v : vertices_at(m.directions, landmarks)) options.keep[v] = 1;
  CompatibleSet set{{}, std::move(m.triangles), std::move(m.shapes)};
  SimplifyReport r;
  simplify_compatible(set, m.directions, options, &r);
  m.triangles = std::move(set.triangles);
  m.shapes = std::move(set.shapes);
  return r;
}

}  // namespace

CompatibleSet overlay_method(const std::vector<TriMesh>& meshes, const InputMaps& input_maps,
                             const OverlayOptions& method, const CompatOptions& options, CompatReport& report) {
  const std::vector<std::vector<Vec3>>& maps = input_maps.maps;
  const std::vector<Vec3>& landmark_directions = input_maps.landmark_directions;
  report.method = "overlay";
  report.grid = "overlay";
  Stopwatch total;
  const size_t n = meshes.size();
  report.schedule = method.schedule == OverlaySchedule::direct ? "direct" : "pairwise";
  report_progress(options.progress, "overlay", 0.0);
  MappedShapes super;
  {
    std::vector<MappedShapes> mapped(n);
    for (size_t i = 0; i < n; ++i) mapped[i] = {meshes[i].triangles, maps[i], {meshes[i].positions}};
    OverlayStats stats;
    try {
      super = overlay(mapped, method.schedule, &stats, method.max_vertices);
    } catch (const OverlayPairError& e) {  // say which inputs were being crossed
      throw SolverError(report.inputs[e.first].name + " with " + report.inputs[e.second].name + ": " + e.what());
    }
    report.passes = std::move(stats.passes);
    report.degenerate_tests = stats.degenerate_tests;
  }
  report.stage_seconds.push_back({"overlay", total.lap()});
  report_progress(options.progress, "clean-up", 0.0);
  report.cleanup = simplify_supermesh(super, {}, landmark_directions);
  report.stage_seconds.push_back({"clean-up", total.lap()});
  if (method.simplify.target_vertices > 0 || method.simplify.max_error != SimplifyOptions{}.max_error) {
    report_progress(options.progress, "simplify", 0.0);
    report.simplify = simplify_supermesh(super, method.simplify, landmark_directions);
    report.stage_seconds.push_back({"simplify", total.lap()});
  }
  report.landmark_outputs = vertices_at(super.directions, landmark_directions);
  report.vertices = static_cast<int>(super.directions.size());
  report.faces = static_cast<int>(super.triangles.size());

  CompatibleSet set;
  set.triangles = std::move(super.triangles);  // only super.directions is needed from here on
  set.shapes = std::move(super.shapes);
  if (options.measure) {
    SerializedProgress progress(options.progress);
    tbb::parallel_for(size_t{0}, n, [&](size_t i) {
      Stopwatch watch;
      report_progress(progress.prefixed(report.inputs[i].name), ": measure", 0.0);
      const SphereLocator locator(meshes[i].triangles, maps[i]);
      measure_output(meshes[i], locator, set.mesh(static_cast<int>(i)), super.directions, report.inputs[i]);
      report.inputs[i].stage_seconds.push_back({"measure", watch.lap()});
    });
    report.stage_seconds.push_back({"measure", total.lap()});
  }
  return set;
}

}  // namespace mm::detail
