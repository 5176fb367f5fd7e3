// The options and the run of `compat`, shared with `view` (compat_options.h).
#include "compat_options.h"

#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/landmarks.h"
#include "progress_bar.h"

namespace mm::cli {
namespace {

std::string fmt_percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f%%", 100 * fraction);
  return text;
}

}  // namespace

std::vector<CLI::Option*> add_compat_options(CLI::App& cmd, CompatArgs& a) {
  std::vector<CLI::Option*> all = {
      cmd.add_option("-m,--method", a.method,
                     "remesh: every input resampled on a common sphere grid (compact, approximate); overlay: the "
                     "supermesh of all maps (exact, sharp edges kept, larger)")
          ->check(CLI::IsMember({"remesh", "overlay"}))
          ->capture_default_str(),
      cmd.add_option("--schedule", a.schedule,
                     "overlay: direct (all maps at once) or pairwise (the thesis's log2 n passes); the same supermesh")
          ->check(CLI::IsMember({"direct", "pairwise"}))
          ->capture_default_str(),
      cmd.add_option(
             "--simplify", a.simplify,
             "overlay: simplify the supermesh to about this many vertices, bounding the error in all shapes at once")
          ->check(CLI::Range(4, std::numeric_limits<int>::max())),
      cmd.add_option("--max-supermesh", a.max_supermesh,
                     "overlay: the most vertices the supermesh may have (each carries every input's position)")
          ->check(CLI::Range(3.0, 2e9))
          ->capture_default_str(),
      cmd.add_option("-g,--grid", a.grid, "Sphere grid: uv:NxM, ico:L, octa:N or adaptive:EPS[,max=V]")
          ->capture_default_str(),
      cmd.add_option(
             "--angle-weight", a.angle_weight,
             "The maps' angle weight: higher keeps angles, lower equalizes areas (default 10 for adaptive grids "
             "and overlay, 0.1 for uniform grids)")
          ->check(CLI::Range(1e-3, 1e3)),
      cmd.add_option("--crease-angle", a.crease_angle,
                     "remesh: put grid vertices on each input's edges sharper than this many degrees (0: off)")
          ->check(CLI::Range(0.0, 179.0))
          ->capture_default_str(),
      cmd.add_flag("--no-fold-repair", a.no_fold_repair,
                   "remesh: leave folded faces as the grid makes them (no vertex moves to unfold them)"),
      cmd.add_option(
             "--align", a.align,
             "Map alignment: auto (world, then inputs alike in shape oriented and registered to one reference), "
             "world (shapes as they stand, about their centroids), principal (principal frames) or none")
          ->check(CLI::IsMember({"auto", "world", "principal", "none"}))
          ->capture_default_str(),
      cmd.add_option(
             "--register", a.frame,
             "Output frames: none (each input's own coordinates), rigid (every output turned and moved onto the "
             "first through the correspondence) or similarity (and scaled)")
          ->check(CLI::IsMember({"none", "rigid", "similarity"}))
          ->capture_default_str(),
      cmd.add_option("--landmarks", a.landmarks, "JSON file of corresponding landmarks per input"),
      cmd.add_flag("--normalize", a.normalize, "Centre each output and scale it to bounding-box diagonal 1"),
      cmd.add_flag("--no-measure", a.no_measure, "Skip the quality report's distances (faster)"),
  };
  auto named = [&](const char* name) { return cmd.get_option(name); };
  a.remesh_only = {named("--grid"), named("--crease-angle"), named("--no-fold-repair")};
  a.overlay_only = {named("--schedule"), named("--simplify"), named("--max-supermesh")};
  return all;
}

CompatOptions compat_options(const CompatArgs& a, const std::vector<std::string>& names) {
  const bool overlay = a.method == "overlay";
  for (CLI::Option* o : overlay ? a.remesh_only : a.overlay_only)
    if (o->count() > 0) throw InvalidInput(o->get_name() + " applies to --method " + (overlay ? "remesh" : "overlay"));
  CompatOptions options;
  if (overlay) {
    OverlayOptions b;
    b.schedule = a.schedule == "pairwise" ? OverlaySchedule::pairwise : OverlaySchedule::direct;
    b.max_vertices = a.max_supermesh;
    if (a.simplify > 0)
      b.simplify = {.target_vertices = a.simplify, .max_error = std::numeric_limits<double>::infinity(), .keep = {}};
    options.method = b;
  } else {
    options.method = RemeshOptions{
        .grid = parse_grid_spec(a.grid), .crease_angle_deg = a.crease_angle, .repair_folds = !a.no_fold_repair};
  }
  options.align = parse_align_mode(a.align);
  options.frame = a.frame == "rigid"        ? OutputFrame::Rigid
                  : a.frame == "similarity" ? OutputFrame::Similarity
                                            : OutputFrame::Own;
  if (a.angle_weight > 0) options.sphere_map.angle_weight = a.angle_weight;
  options.normalize = a.normalize;
  options.measure = !a.no_measure;
  if (!a.landmarks.empty()) options.landmarks = read_landmarks(a.landmarks, names);
  return options;
}

CompatRun run_compat(const CompatArgs& a, const std::vector<std::filesystem::path>& paths) {
  CompatRun run;
  run.names = object_names(paths);
  // Options that cannot apply are refused before any file is read.
  CompatOptions options = compat_options(a, run.names);
  for (const auto& p : paths) {
    run.inputs.push_back(load_mesh(p));
    require_morphable(run.inputs.back(), p.string());  // the message names the file
  }
  CompatResult made = [&] {
    ProgressBar bar;  // cleared before the notes below
    options.progress = bar.callback();
    return make_compatible(run.inputs, run.names, options);
  }();
  for (size_t i = 0; i < paths.size(); ++i)
    if (made.report.inputs[i].reoriented) std::cerr << paths[i].string() << ": faces re-oriented to point outward\n";
  for (const std::string& w : made.report.frame_warnings)
    std::cerr << "multimorph: note: " << w << "; blends between them pass through collapsed shapes "
              << "(--register rigid writes every output in the first one's frame)\n";
  for (const std::string& w : made.report.landmark_warnings) std::cerr << "multimorph: note: " << w << "\n";
  if (!made.report.size_warning.empty())
    std::cerr << "multimorph: note: " << made.report.size_warning
              << "; blends are dominated by the largest (--normalize scales every output to diagonal 1; render "
                 "--sheet frames each tile on its own, --frame common at one scale)\n";
  run.set = std::move(made.set);
  run.report = std::move(made.report);
  return run;
}

void print_compat_report(const CompatibleSet& set, const CompatReport& report, bool measured) {
  std::printf("compatible set: %d objects, %d vertices, %d faces each (%s %s)\n", set.num_objects(), set.num_vertices(),
              static_cast<int>(set.triangles.size()), report.method == "overlay" ? "supermesh," : "grid",
              report.method != "overlay"            ? report.grid.c_str()
              : report.simplify.vertices_before > 0 ? "simplified"
                                                    : "exact");
  for (size_t p = 0; p < report.passes.size(); ++p) {
    std::printf("  overlay pass %zu (%s): %d merge(s), %d crossings, supermesh vertices", p + 1,
                report.schedule.c_str(), report.passes[p].merges, report.passes[p].crossings);
    for (int v : report.passes[p].vertices) std::printf(" %d", v);
    std::printf(" (%.2f s)\n", report.passes[p].seconds);
  }
  if (report.cleanup.vertices_before > 0)
    std::printf("  exact clean-up: %d -> %d vertices\n", report.cleanup.vertices_before, report.cleanup.vertices_after);
  if (report.simplify.vertices_before > 0)
    std::printf("  simplified: %d -> %d vertices\n", report.simplify.vertices_before, report.simplify.vertices_after);
  if (measured)
    std::printf("  %-16s %9s %9s %11s %9s %9s %15s %19s\n", "object", "in verts", "in faces", "map |log A|",
                "Hausdorff", "RMS", "normal dev mean/max", "folded faces (area)");
  else
    std::printf("  %-16s %9s %9s %11s\n", "object", "in verts", "in faces", "map |log A|");
  for (const CompatInputReport& r : report.inputs) {
    if (measured)
      std::printf("  %-16s %9d %9d %11.3f %8.3f%% %8.3f%% %9.1f° / %5.1f° %8d (%7.4f%%)\n", r.name.c_str(),
                  r.input_vertices, r.input_faces, r.sphere_map.mean_log_area_ratio, 100 * r.hausdorff, 100 * r.rms,
                  r.mean_normal_deviation_deg, r.max_normal_deviation_deg, r.folded_faces,
                  100 * r.folded_area_fraction);
    else
      std::printf("  %-16s %9d %9d %11.3f\n", r.name.c_str(), r.input_vertices, r.input_faces,
                  r.sphere_map.mean_log_area_ratio);
  }
  if (measured)
    std::printf(
        "  (map |log A|: the sphere map's mean area distortion; Hausdorff, RMS: output to input, %% of the input's "
        "diagonal;\n   normal dev: angle between an output face and the input surface under its centre, mean and "
        "largest;\n   folded faces: output faces turned more than 90° from the surface, left after the fold repair)\n");
  for (const CompatInputReport& r : report.inputs) {
    const InputRegistration& g = r.registration;
    if (g.reference) {
      std::printf("  registration: %s is the reference\n", r.name.c_str());
      continue;
    }
    if (g.kept_because.empty() && !g.registered && !g.alike) continue;  // not registered at all (--align world, ...)
    if (!g.alike) {
      std::printf("  registration: %s not matched: %s\n", r.name.c_str(), g.kept_because.c_str());
      continue;
    }
    std::printf("  registration: %s turned %.0f° (residual %.2f%%, runner-up %.2f%%), %s\n", r.name.c_str(),
                g.orientation_deg, 100 * g.orientation_score, 100 * g.runner_up_score,
                g.registered
                    ? (std::string(g.untangled ? "warped (targets untangled): " : "warped (coarse to fine): ") +
                       fmt_percent(g.residual_before) + " -> " + fmt_percent(g.residual))
                          .c_str()
                    : ("own map kept: " + g.kept_because).c_str());
    if (r.follow.matched > 0)
      std::printf("  correspondence: %s follows the reference's remesh, %d of %d matched vertices all the way\n",
                  r.name.c_str(), r.follow.reached, r.follow.matched);
    if (r.meet.matched > 0)
      std::printf(
          "  correspondence: the reference %s meets the others where they stuck, %d of %d vertices all the way\n",
          r.name.c_str(), r.meet.reached, r.meet.matched);
  }
  int before = 0, after = 0, moves = 0, on_creases = 0, creases = 0;
  for (const CompatInputReport& r : report.inputs) {
    before += r.folded_before_repair, after += r.folded_faces, moves += r.repair_moves;
    on_creases += r.creases.snapped, creases += r.creases.creases - r.creases.rejected_creases;
  }
  if (on_creases > 0) std::printf("  creases: %d vertices put on %d crease(s)\n", on_creases, creases);
  if (before > 0 && measured) {
    std::printf("  fold repair: %d folded faces -> %d (%d vertex moves", before, after, moves);
    if (report.grid_fold_rounds > 0)
      std::printf("; the grid split %d more time(s) where folds stayed", report.grid_fold_rounds);
    std::printf(")\n");
  }
  if (!report.grid_reached_tolerance)
    std::printf(
        "  note: the adaptive grid reached its vertex or pass limit before every input was within tolerance "
        "(worst %.3f%%)\n",
        100 * report.grid_worst_error);
}

}  // namespace mm::cli
