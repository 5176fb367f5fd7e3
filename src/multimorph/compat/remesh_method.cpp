// Method A of make_compatible: every input remeshed on one sphere grid (detail/methods.h).
#include <tbb/parallel_for.h>

#include <optional>

#include "multimorph/compat/detail/methods.h"
#include "multimorph/compat/follow_reference.h"
#include "multimorph/core/stopwatch.h"

namespace mm::detail {
namespace {

// How far from a reference's remesh vertex a matched input point may lie (follow_reference), as a
// fraction of the reference's diagonal.
constexpr double kFollowDistance = 0.01;

// Where the reference's remesh meets the registered inputs: the grid vertices where exactly one of
// them stuck short of its matches (`stuck`, per input), the reference's creases and landmarks
// aside, each with that input's point carried onto the reference's surface through its placed
// vertices (`carried`; the reference's own vertex elsewhere). `fixed`: the other grid vertices.
struct Meeting {
  std::vector<Vec3> carried;
  std::vector<char> fixed;
};
Meeting meeting_points(const std::vector<TriMesh>& meshes, const InputMaps& input_maps,
                       const std::vector<InputRemesh>& out, const std::vector<std::optional<SphereLocator>>& locators,
                       const std::vector<std::vector<char>>& stuck, const std::vector<char>& pinned) {
  const InputRemesh& reference = out[input_maps.reference];
  const size_t nv = reference.positions.size();
  std::vector<int> stuck_count(nv, 0), stuck_input(nv, -1);
  for (size_t i = 0; i < stuck.size(); ++i)
    for (size_t v = 0; v < stuck[i].size(); ++v)
      if (stuck[i][v]) ++stuck_count[v], stuck_input[v] = static_cast<int>(i);
  Meeting m{reference.positions, std::vector<char>(nv, 1)};
  std::vector<std::vector<int>> to_carry(stuck.size());
  for (size_t v = 0; v < nv; ++v)
    if (stuck_count[v] == 1 && (reference.on_crease.empty() || !reference.on_crease[v]) &&
        (pinned.empty() || !pinned[v]))
      to_carry[stuck_input[v]].push_back(static_cast<int>(v)), m.fixed[v] = 0;
  for (size_t i = 0; i < to_carry.size(); ++i) {
    if (to_carry[i].empty()) continue;
    std::vector<Vec3> d(to_carry[i].size());
    for (size_t k = 0; k < d.size(); ++k) d[k] = out[i].directions[to_carry[i][k]];
    // The input as registration placed it on the reference's surface, sampled through its own map.
    const TriMesh placed{input_maps.placed[i], meshes[i].triangles};
    const std::vector<Vec3> on_reference = sample_surface({&placed, &input_maps.maps[i]}, *locators[i], d);
    for (size_t k = 0; k < d.size(); ++k) m.carried[to_carry[i][k]] = on_reference[k];
  }
  return m;
}

}  // namespace

InputRemesh remesh_input(const MappedSurface& surface, const SphereLocator& locator, const SphereGrid& grid,
                         const RemeshOptions& method, double tolerance, const std::vector<char>& pinned,
                         CompatInputReport& r) {
  Stopwatch watch;
  InputRemesh out{sample_surface(surface, locator, grid.directions), grid.directions, {}};
  r.stage_seconds.push_back({"remesh", watch.lap()});
  const double distance = tolerance * bounding_box(*surface.mesh).diagonal();
  if (method.crease_angle_deg > 0) {
    out.on_crease = snap_to_creases(surface, locator, grid.triangles, method.crease_angle_deg, distance, out.directions,
                                    out.positions, &r.creases, pinned);
    r.stage_seconds.push_back({"creases", watch.lap()});
  }
  if (method.repair_folds) {
    const FoldRepairReport repair =
        repair_folds(surface, locator, grid.triangles, distance, out.directions, out.positions, pinned);
    r.folded_before_repair = repair.folded_before;
    r.repair_moves = repair.moved;
    r.stage_seconds.push_back({"fold repair", watch.lap()});
  }
  return out;
}

CompatibleSet remesh_method(const std::vector<TriMesh>& meshes, const InputMaps& input_maps,
                            const RemeshOptions& method, const CompatOptions& options, CompatReport& report) {
  const std::vector<std::vector<Vec3>>& maps = input_maps.maps;
  const std::vector<Vec3>& landmark_directions = input_maps.landmark_directions;
  const GridSpec& spec = method.grid;
  report.grid = spec.name;
  Stopwatch total;
  const size_t n = meshes.size();

  // The common grid.
  std::vector<MappedSurface> surfaces;
  for (size_t i = 0; i < n; ++i) surfaces.push_back({&meshes[i], &maps[i]});
  SphereGrid grid;
  if (spec.kind == GridSpec::Kind::Adaptive) {
    AdaptiveGridReport adaptive;
    grid = adaptive_grid(surfaces, spec, &adaptive, options.progress, method.repair_folds);
    report.grid_reached_tolerance = adaptive.reached_tolerance;
    report.grid_worst_error = adaptive.worst_error;
    report.grid_fold_rounds = adaptive.fold_rounds;
  } else {
    grid = make_grid(spec);
  }
  std::vector<char> pinned;
  if (!landmark_directions.empty()) {
    report.landmark_outputs = place_grid_vertices(grid, landmark_directions);
    pinned.assign(grid.directions.size(), 0);
    for (int v : report.landmark_outputs) pinned[v] = 1;
  }
  report.vertices = static_cast<int>(grid.directions.size());
  report.faces = static_cast<int>(grid.triangles.size());
  report.stage_seconds.push_back({"grid", total.lap()});

  // Each input remeshed on it (remesh_input); the reference's remesh relaxed (relax_remesh); the
  // registered inputs then follow it through the correspondence (follow_reference); each output
  // measured.
  const double tolerance = spec.kind == GridSpec::Kind::Adaptive ? spec.epsilon : 0.0;
  SerializedProgress progress(options.progress);
  std::vector<std::optional<SphereLocator>> locators(n);
  const auto follows = [&](size_t i) {
    return !input_maps.placed.empty() && !input_maps.placed[i].empty() && static_cast<int>(i) != input_maps.reference;
  };
  bool followed = false;
  for (size_t i = 0; i < n; ++i) followed |= follows(i);
  std::vector<InputRemesh> out(n);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    report_progress(progress.prefixed(report.inputs[i].name), ": remesh", 0.0);
    locators[i].emplace(meshes[i].triangles, maps[i]);
    out[i] = remesh_input(surfaces[i], *locators[i], grid, method, tolerance, pinned, report.inputs[i]);
  });
  if (followed && method.relax_rounds > 0 && tolerance > 0) {
    // The reference's remesh is what the others copy, its needles (where its map stretches the grid)
    // included: relaxed first on its own surface, its creases and landmarks kept. Only within an
    // adaptive grid's tolerance: on a uniform grid (none) a follower's moves may take no face further
    // from its surface, and cannot retrace the reference's (the G and its turned copy, identical but
    // for the turn: 2 % apart at worst with relaxation, 0.008 % without).
    const int ref = input_maps.reference;
    Stopwatch watch;
    report_progress(progress.prefixed(report.inputs[ref].name), ": relax", 0.0);
    std::vector<char> fixed = out[ref].on_crease;
    if (!pinned.empty()) {
      fixed.resize(pinned.size(), 0);
      for (size_t v = 0; v < pinned.size(); ++v) fixed[v] |= pinned[v];
    }
    const double diagonal = bounding_box(meshes[ref]).diagonal();
    relax_remesh(surfaces[ref], *locators[ref], grid.triangles, method.relax_rounds, kFollowDistance * diagonal,
                 tolerance * diagonal, out[ref].directions, out[ref].positions, fixed);
    report.inputs[ref].stage_seconds.push_back({"relax", watch.lap()});
  }
  const int ref = input_maps.reference;
  const double reach = followed ? kFollowDistance * bounding_box(meshes[ref]).diagonal() : 0.0;
  std::vector<std::vector<char>> stuck(n);
  const auto follow = [&](size_t i, const std::vector<char>& fixed) {
    const double distance = tolerance * bounding_box(meshes[i]).diagonal();
    return follow_reference(surfaces[i], *locators[i], grid.triangles, input_maps.placed[i], out[ref].positions, reach,
                            distance, out[i].directions, out[i].positions, fixed, &stuck[i]);
  };
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    if (!follows(i)) return;
    Stopwatch watch;
    report_progress(progress.prefixed(report.inputs[i].name), ": follow the reference", 0.0);
    report.inputs[i].follow = follow(i, pinned);
    report.inputs[i].stage_seconds.push_back({"follow reference", watch.lap()});
  });
  if (followed && method.meet_stuck) {
    // Where one input stuck short of its matches (a part that would have to slide past its own
    // grid triangles), the reference's remesh meets it there instead (meeting_points), under
    // follow_reference's checks; any other input follows the reference again there. Where two or
    // more stuck there is no one point to meet.
    Stopwatch watch;
    report_progress(progress.prefixed(report.inputs[ref].name), ": meet the others", 0.0);
    const Meeting meeting = meeting_points(meshes, input_maps, out, locators, stuck, pinned);
    const std::vector<char>& fixed = meeting.fixed;
    const size_t nv = fixed.size();
    const double distance = tolerance * bounding_box(meshes[ref]).diagonal();
    report.inputs[ref].meet =
        follow_reference(surfaces[ref], *locators[ref], grid.triangles, meshes[ref].positions, meeting.carried, reach,
                         distance, out[ref].directions, out[ref].positions, fixed);
    report.inputs[ref].stage_seconds.push_back({"meet the others", watch.lap()});
    if (n > 2 && report.inputs[ref].meet.reached > 0)
      tbb::parallel_for(size_t{0}, n, [&](size_t i) {
        if (!follows(i)) return;
        Stopwatch again;
        std::vector<char> keep(nv);  // the others follow again where the reference may have moved
        for (size_t v = 0; v < nv; ++v) keep[v] = fixed[v] || stuck[i][v];
        (void)follow(i, keep);
        report.inputs[i].stage_seconds.push_back({"follow the reference again", again.lap()});
      });
  }
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    CompatInputReport& r = report.inputs[i];
    if (!follows(i)) return;
    Stopwatch watch;
    const double distance = tolerance * bounding_box(meshes[i]).diagonal();
    if (method.repair_folds) {  // the grid moved: folds that did not open before may open now
      r.repair_moves +=
          repair_folds(surfaces[i], *locators[i], grid.triangles, distance, out[i].directions, out[i].positions, pinned)
              .moved;
      r.stage_seconds.push_back({"fold repair after following", watch.lap()});
    }
  });
  CompatibleSet set;
  set.triangles = grid.triangles;
  set.shapes.resize(n);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    CompatInputReport& r = report.inputs[i];
    TriMesh remeshed{std::move(out[i].positions), grid.triangles};
    if (options.measure) {
      Stopwatch watch;
      report_progress(progress.prefixed(r.name), ": measure", 0.0);
      measure_output(meshes[i], *locators[i], remeshed, out[i].directions, r);
      r.stage_seconds.push_back({"measure", watch.lap()});
    }
    set.shapes[i] = std::move(remeshed.positions);
  });
  report.stage_seconds.push_back({"remesh and measure", total.lap()});
  return set;
}

}  // namespace mm::detail
