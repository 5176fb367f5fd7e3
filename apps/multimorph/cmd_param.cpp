// multimorph param IN -o OUT [--method ...] [--no-area-balance] [--angle-weight A] [--report FILE.json]
#include <cstdio>

#include "cli.h"
#include "json_reports.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/param/sphere_map.h"
#include "progress_bar.h"

namespace mm::cli {

void add_param_command(CLI::App& app, int& result) {
  struct Options {
    std::string input, output, report;
    std::string method = "auto";
    bool no_area_balance = false;
    double angle_weight = kDefaultAngleWeight;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("param", "Spherical parametrization: write the map as a mesh on the unit sphere");
  cmd->add_option("input", opt->input, "A closed, manifold, genus-0 mesh")->required();
  cmd->add_option("-o,--output", opt->output,
                  "The map: same connectivity and vertex order, positions on the unit sphere")
      ->required();
  cmd->add_option("-m,--method", opt->method, "auto, conformal, tutte or progressive")
      ->check(CLI::IsMember({"auto", "conformal", "tutte", "progressive"}))
      ->capture_default_str();
  cmd->add_flag("--no-area-balance", opt->no_area_balance, "Skip the area-distortion reduction");
  cmd->add_option(
         "--angle-weight", opt->angle_weight,
         "Area balancing's angle weight: higher keeps angles, lower equalizes areas (compat uses 10 on adaptive grids)")
      ->check(CLI::Range(1e-3, 1e3))
      ->capture_default_str();
  cmd->add_option("--report", opt->report, "Write the distortion report as JSON");
  cmd->callback([opt, &result] {
    refuse_overwriting_inputs(opt->output, {opt->input});
    if (!opt->report.empty()) refuse_overwriting_inputs(opt->report, {opt->input});
    check_output_file(opt->output);
    if (!opt->report.empty()) check_output_file(opt->report);
    const TriMesh mesh = load_morph_input(opt->input);
    SphereMapOptions options;
    options.method = parse_sphere_map_method(opt->method);
    options.area_balance = !opt->no_area_balance;
    options.angle_weight = opt->angle_weight;
    ProgressBar bar;
    options.progress = bar.callback();
    const SphereMap map = sphere_map(mesh, options);
    write_mesh(opt->output, TriMesh{map.directions, mesh.triangles});
    if (!opt->report.empty()) write_file_atomically(opt->report, sphere_map_report_json(map.report).dump(2) + "\n");
    const SphereMapReport& r = map.report;
    double seconds = 0;
    for (const auto& s : r.stage_seconds) seconds += s.second;
    std::printf("%s: %d vertices, %d faces -> %s (method %s%s)\n", opt->input.c_str(), mesh.num_vertices(),
                mesh.num_faces(), opt->output.c_str(), r.method.c_str(),
                r.fallback_reason.empty() ? "" : (", " + r.fallback_reason).c_str());
    std::printf("  area distortion: mean |log ratio| %.3f, ratio in [%.3g, %.3g]; angle: mean qc %.3f, max %.3g\n",
                r.mean_log_area_ratio, r.min_area_ratio, r.max_area_ratio, r.mean_qc, r.max_qc);
    std::printf("  flips before repair %d, smallest spherical triangle %.3g sr, %.2f s\n", r.flips_before_repair,
                r.min_spherical_area, seconds);
    result = kOk;
  });
}

}  // namespace mm::cli
