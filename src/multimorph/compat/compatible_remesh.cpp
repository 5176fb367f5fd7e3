#include "multimorph/compat/compatible_remesh.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <mutex>
#include <numbers>

#include "multimorph/compat/align.h"
#include "multimorph/compat/overlay.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/compat/remesh.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"

namespace mm {
namespace {

// The inputs are processed in parallel; the callback must never be called concurrently.
class SerializedProgress {
 public:
  explicit SerializedProgress(const ProgressCallback& callback) : callback_(callback) {}
  [[nodiscard]] ProgressCallback prefixed(std::string prefix) {
    if (!callback_) return {};
    return [this, prefix = std::move(prefix)](std::string_view stage, double fraction) {
      const std::lock_guard lock(mutex_);
      callback_(prefix + std::string(stage), fraction);
    };
  }

 private:
  const ProgressCallback& callback_;
  std::mutex mutex_;
};

// Angle between each output face's normal and the input's normal where the face's centre maps
// (`directions`: the output's vertices on the sphere).
void normal_deviation(const TriMesh& input, const SphereLocator& locator, const TriMesh& output,
                      const std::vector<Vec3>& directions, CompatInputReport& r) {
  const std::vector<double> agreement = normal_agreement(input, locator, output.triangles, output.positions, directions);
  double sum = 0, worst = 0, area = 0, folded_area = 0;
  for (size_t f = 0; f < agreement.size(); ++f) {
    const double angle = std::acos(agreement[f]) * 180.0 / std::numbers::pi;
    const Tri& t = output.triangles[f];
    const double a = (output.positions[t[1]] - output.positions[t[0]])
                         .cross(output.positions[t[2]] - output.positions[t[0]]).norm();
    worst = std::max(worst, angle);
    if (agreement[f] < kFoldCosine) ++r.folded_faces, folded_area += a;
    sum += a * angle;
    area += a;
  }
  r.max_normal_deviation_deg = worst;
  r.mean_normal_deviation_deg = area > 0 ? sum / area : 0;
  r.folded_area_fraction = area > 0 ? folded_area / area : 0;
}

// Metro-style distances and normal deviation of one output against its input.
void measure(const TriMesh& input, const SphereLocator& locator, const TriMesh& output,
             const std::vector<Vec3>& directions, CompatInputReport& r) {
  const double diag = bounding_box(input).diagonal();
  const SurfaceDistance d = surface_distance(output, input, {.face_samples = std::max(50000, 2 * input.num_faces())});
  r.hausdorff = d.hausdorff() / diag;
  r.rms = d.rms() / diag;
  normal_deviation(input, locator, output, directions, r);
}

// Compatible simplification of a supermesh with its map. The default options are the exact
// clean-up: collapses that change no shape (regions flat in every shape, coincident
// vertices and zero-area cells where the maps were degenerate).
SimplifyReport simplify_supermesh(MappedShapes& m, const SimplifyOptions& options = {}) {
  CompatibleSet set{{}, std::move(m.triangles), std::move(m.shapes)};
  SimplifyReport r;
  simplify_compatible(set, m.directions, options, &r);
  m.triangles = std::move(set.triangles);
  m.shapes = std::move(set.shapes);
  return r;
}

void normalize_in_place(std::vector<Vec3>& positions) {
  const BoundingBox box = bounding_box(TriMesh{positions, {}});
  const double scale = box.diagonal() > 0 ? 1.0 / box.diagonal() : 1.0;
  for (Vec3& p : positions) p = (p - box.center()) * scale;
}

}  // namespace

double default_angle_weight(const GridSpec& grid, bool overlay) {
  return overlay || grid.kind == GridSpec::Kind::Adaptive ? 10.0 : SphereMapOptions{}.angle_weight;
}

std::vector<std::vector<Vec3>> aligned_sphere_maps(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                                   const CompatOptions& options, double angle_weight, CompatReport& report) {
  if (!(angle_weight > 0) || !std::isfinite(angle_weight))
    throw InvalidInput("the maps' angle weight must be a positive number, not " + std::to_string(angle_weight));
  if (meshes.size() < 2) throw InvalidInput("compat needs at least two meshes");
  if (names.size() != meshes.size()) throw InvalidInput("compat: one name per mesh is needed");
  if (!options.landmarks.empty()) {
    if (options.landmarks.size() != meshes.size()) throw InvalidInput("landmarks: one list per input is needed");
    for (size_t i = 0; i < meshes.size(); ++i)
      if (options.landmarks[i].size() != options.landmarks[0].size() || options.landmarks[i].empty())
        throw InvalidInput("landmarks: " + names[i] + " has " + std::to_string(options.landmarks[i].size()) +
                           " landmarks, " + names[0] + " has " + std::to_string(options.landmarks[0].size()));
  }
  for (size_t i = 0; i < meshes.size(); ++i) require_morphable(meshes[i], names[i]);

  Stopwatch total;
  const size_t n = meshes.size();
  report.inputs.resize(n);
  std::vector<std::vector<Vec3>> maps(n);
  // The inputs are independent here, so they run in parallel (TBB shares the cores with the
  // maps' own parallel loops).
  SerializedProgress progress(options.progress);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    CompatInputReport& r = report.inputs[i];
    r.name = names[i];
    r.input_vertices = meshes[i].num_vertices();
    r.input_faces = meshes[i].num_faces();
    Stopwatch watch;
    SphereMapOptions map_options = options.sphere_map;
    map_options.angle_weight = angle_weight;
    map_options.progress = progress.prefixed("sphere map " + names[i] + ": ");
    SphereMap map = sphere_map(meshes[i], map_options);
    r.sphere_map = map.report;
    r.stage_seconds.push_back({"sphere map", watch.lap()});
    maps[i] = options.align == AlignMode::None ? std::move(map.directions)
              : align_to_shape(meshes[i], map.directions,
                               options.align == AlignMode::Principal ? AlignFrame::Principal : AlignFrame::World);
    r.stage_seconds.push_back({"align", watch.lap()});
  });
  if (options.align == AlignMode::Auto) {
    Stopwatch watch;
    SphereMapOptions map_options = options.sphere_map;
    map_options.angle_weight = angle_weight;
    std::vector<SphereMapReport> reports;
    for (const CompatInputReport& r : report.inputs) reports.push_back(r.sphere_map);
    const std::vector<InputRegistration> reg = register_maps(meshes, maps, reports, {.sphere_map = map_options});
    for (size_t i = 0; i < n; ++i) {
      report.inputs[i].registration = reg[i];
      report.inputs[i].sphere_map = reports[i];
    }
    report.stage_seconds.push_back({"registration", watch.lap()});
  }
  if (!options.landmarks.empty()) {
    std::vector<Vec3> targets;
    for (int v : options.landmarks[0]) {
      if (v < 0 || v >= meshes[0].num_vertices())
        throw InvalidInput("landmarks: " + names[0] + " has no vertex " + std::to_string(v));
      targets.push_back(maps[0][v]);
    }
    for (size_t i = 1; i < n; ++i) {
      Stopwatch watch;
      LandmarkFit fit = fit_landmarks(meshes[i].triangles, maps[i], options.landmarks[i], targets);
      maps[i] = std::move(fit.directions);
      report.inputs[i].landmark_error_deg = fit.max_error * 180.0 / std::numbers::pi;
      report.inputs[i].stage_seconds.push_back({"landmarks", watch.lap()});
    }
  }
  report.stage_seconds.push_back({"sphere maps", total.lap()});
  return maps;
}

InputRemesh remesh_input(const MappedSurface& surface, const SphereLocator& locator, const SphereGrid& grid,
                         const CompatOptions& options, double tolerance, CompatInputReport& r) {
  Stopwatch watch;
  InputRemesh out{sample_surface(surface, locator, grid.directions), grid.directions};
  r.stage_seconds.push_back({"remesh", watch.lap()});
  const double distance = tolerance * bounding_box(*surface.mesh).diagonal();
  if (options.crease_angle_deg > 0) {
    (void)snap_to_creases(surface, locator, grid.triangles, options.crease_angle_deg, distance, out.directions,
                          out.positions, &r.creases);
    r.stage_seconds.push_back({"creases", watch.lap()});
  }
  if (options.repair_folds) {
    const FoldRepairReport repair = repair_folds(surface, locator, grid.triangles, distance, out.directions, out.positions);
    r.folded_before_repair = repair.folded_before;
    r.repair_moves = repair.moved;
    r.stage_seconds.push_back({"fold repair", watch.lap()});
  }
  return out;
}

CompatibleSet remesh_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                const CompatOptions& options, CompatReport* report_out) {
  const GridSpec spec = parse_grid_spec(options.grid);
  if (!(options.crease_angle_deg >= 0 && options.crease_angle_deg < 180))
    throw InvalidInput("the crease angle must be in [0, 180) degrees, not " + std::to_string(options.crease_angle_deg));
  CompatReport report;
  report.grid = spec.name;
  report.angle_weight = options.angle_weight.value_or(default_angle_weight(spec, false));
  Stopwatch total;
  const size_t n = meshes.size();
  // 1. Sphere maps, aligned.
  const std::vector<std::vector<Vec3>> maps = aligned_sphere_maps(meshes, names, options, report.angle_weight, report);
  total.lap();
  SerializedProgress progress(options.progress);

  // 2. The common grid.
  std::vector<MappedSurface> surfaces;
  for (size_t i = 0; i < n; ++i) surfaces.push_back({&meshes[i], &maps[i]});
  SphereGrid grid;
  if (spec.kind == GridSpec::Kind::Adaptive) {
    AdaptiveGridReport adaptive;
    grid = adaptive_grid(surfaces, spec, &adaptive, options.progress, options.repair_folds);
    report.grid_reached_tolerance = adaptive.reached_tolerance;
    report.grid_worst_error = adaptive.worst_error;
    report.grid_fold_rounds = adaptive.fold_rounds;
  } else {
    grid = make_grid(spec);
  }
  report.vertices = static_cast<int>(grid.directions.size());
  report.faces = static_cast<int>(grid.triangles.size());
  report.stage_seconds.push_back({"grid", total.lap()});

  // 3. Remesh each input on it (remesh_input); 4. measure.
  const double tolerance = spec.kind == GridSpec::Kind::Adaptive ? spec.epsilon : 0.0;
  CompatibleSet set;
  set.names = names;
  set.triangles = grid.triangles;
  set.shapes.resize(n);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    CompatInputReport& r = report.inputs[i];
    Stopwatch watch;
    const ProgressCallback input_progress = progress.prefixed(names[i]);
    report_progress(input_progress, ": remesh", 0.0);
    const SphereLocator locator(meshes[i].triangles, maps[i]);
    InputRemesh out = remesh_input(surfaces[i], locator, grid, options, tolerance, r);
    (void)watch.lap();  // remesh_input timed its own stages
    TriMesh remeshed{std::move(out.positions), grid.triangles};
    const std::vector<Vec3>& directions = out.directions;
    if (options.measure) {
      report_progress(input_progress, ": measure", 0.0);
      measure(meshes[i], locator, remeshed, directions, r);
      r.stage_seconds.push_back({"measure", watch.lap()});
    }
    if (options.normalize) normalize_in_place(remeshed.positions);
    set.shapes[i] = std::move(remeshed.positions);
  });
  report.stage_seconds.push_back({"remesh and measure", total.lap()});
  if (report_out) *report_out = std::move(report);
  return set;
}

CompatibleSet overlay_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                 const CompatOptions& options, CompatReport* report_out) {
  CompatReport report;
  report.method = "overlay";
  report.grid = "overlay";
  report.angle_weight = options.angle_weight.value_or(default_angle_weight({}, true));
  Stopwatch total;
  const std::vector<std::vector<Vec3>> maps = aligned_sphere_maps(meshes, names, options, report.angle_weight, report);
  total.lap();

  const size_t n = meshes.size();
  report.schedule = options.schedule == OverlaySchedule::direct ? "direct" : "pairwise";
  report_progress(options.progress, "overlay", 0.0);
  MappedShapes super;
  {
    std::vector<MappedShapes> mapped(n);
    for (size_t i = 0; i < n; ++i) mapped[i] = {meshes[i].triangles, maps[i], {meshes[i].positions}};
    OverlayStats stats;
    try {
      super = overlay(mapped, options.schedule, &stats);
    } catch (const OverlayPairError& e) {  // say which inputs were being crossed
      throw SolverError(names[e.first] + " with " + names[e.second] + ": " + e.what());
    }
    report.passes = std::move(stats.passes);
    report.degenerate_tests = stats.degenerate_tests;
  }
  report.stage_seconds.push_back({"overlay", total.lap()});
  report_progress(options.progress, "clean-up", 0.0);
  report.cleanup = simplify_supermesh(super);
  report.stage_seconds.push_back({"clean-up", total.lap()});
  if (options.simplify.target_vertices > 0 || options.simplify.max_error != SimplifyOptions{}.max_error) {
    report_progress(options.progress, "simplify", 0.0);
    report.simplify = simplify_supermesh(super, options.simplify);
    report.stage_seconds.push_back({"simplify", total.lap()});
  }
  report.vertices = static_cast<int>(super.directions.size());
  report.faces = static_cast<int>(super.triangles.size());

  CompatibleSet set;
  set.names = names;
  set.triangles = std::move(super.triangles);  // only super.directions is needed from here on
  set.shapes = std::move(super.shapes);
  SerializedProgress progress(options.progress);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    if (options.measure) {
      Stopwatch watch;
      report_progress(progress.prefixed(names[i]), ": measure", 0.0);
      const SphereLocator locator(meshes[i].triangles, maps[i]);
      measure(meshes[i], locator, set.mesh(static_cast<int>(i)), super.directions, report.inputs[i]);
      report.inputs[i].stage_seconds.push_back({"measure", watch.lap()});
    }
    if (options.normalize) normalize_in_place(set.shapes[i]);
  });
  report.stage_seconds.push_back({"measure", total.lap()});
  if (report_out) *report_out = std::move(report);
  return set;
}

}  // namespace mm
