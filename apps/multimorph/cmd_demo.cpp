// multimorph demo [-o DIR]: the whole pipeline on built-in shapes. Grows with each stage.
#include <chrono>
#include <cstdio>

#include "cli.h"
#include "json_reports.h"
#include "multimorph/compat/compatible_remesh.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
#include "progress_bar.h"

namespace mm::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void add_demo_command(CLI::App& app, int& result) {
  struct Options {
    std::string dir = "multimorph-demo";
    int resolution = 24;
    std::string grid = "adaptive:0.003,max=30000";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the pipeline on the built-in shapes and say what was written");
  cmd->add_option("-o,--output", opt->dir, "Output directory")->capture_default_str();
  cmd->add_option("-r,--resolution", opt->resolution, "Resolution of the built-in shapes")->capture_default_str();
  cmd->add_option("-g,--grid", opt->grid, "Grid of the compatible set")->capture_default_str();
  cmd->callback([opt, &result] {
    const auto start = std::chrono::steady_clock::now();
    const std::filesystem::path root = opt->dir;
    const std::filesystem::path shapes_dir = root / "shapes", maps_dir = root / "maps", set_dir = root / "compat";
    for (const auto& d : {shapes_dir, maps_dir, set_dir}) std::filesystem::create_directories(d);
    ProgressBar bar;

    // 1. Shapes, written and read back: the file is what a user gets.
    std::printf("1. built-in shapes at resolution %d -> %s/\n", opt->resolution, shapes_dir.string().c_str());
    std::printf("   %-13s %8s %8s %6s  %-10s %11s %8s\n", "shape", "vertices", "faces", "genus", "verdict", "map |log A|",
                "map s");
    int failures = 0;
    std::vector<TriMesh> shapes;
    for (const std::string& name : shape_names()) {
      const std::filesystem::path file = shapes_dir / (name + ".obj");
      write_mesh(file, make_shape(name, {.resolution = opt->resolution}));
      TriMesh mesh = read_mesh(file);
      const MeshReport r = analyze(mesh);
      const bool expected = name == "torus" ? (!r.morphable() && r.genus == 1) : r.morphable();
      if (!expected) ++failures;
      std::string map_text = "-", seconds_text = "-";
      if (r.morphable()) {  // 2. its sphere map
        SphereMapOptions map_options;
        map_options.progress = bar.callback();
        const SphereMap map = sphere_map(mesh, map_options);
        write_mesh(maps_dir / (name + ".obj"), TriMesh{map.directions, mesh.triangles});
        double s = 0;
        for (const auto& stage : map.report.stage_seconds) s += stage.second;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3f", map.report.mean_log_area_ratio);
        map_text = buf;
        std::snprintf(buf, sizeof buf, "%.2f", s);
        seconds_text = buf;
      }
      std::printf("   %-13s %8d %8d %6d  %-10s %11s %8s%s\n", name.c_str(), r.num_vertices, r.num_faces, r.genus,
                  r.morphable() ? "usable" : "genus 1", map_text.c_str(), seconds_text.c_str(),
                  expected ? "" : "  <-- UNEXPECTED");
      shapes.push_back(std::move(mesh));
    }
    std::printf("2. sphere maps (bijective, checked exactly) -> %s/\n", maps_dir.string().c_str());

    // 3. A compatible set of the thesis's first multimorph study: cube + letter G + cylinder,
    //    plus the two shapes its remeshing failed on.
    const std::vector<std::string> set_names = {"cube", "letter_g", "cylinder", "bowling_pin", "hose"};
    std::vector<TriMesh> inputs;
    for (const std::string& n : set_names)
      inputs.push_back(shapes[std::find(shape_names().begin(), shape_names().end(), n) - shape_names().begin()]);
    CompatOptions options;
    options.grid = opt->grid;
    options.progress = bar.callback();
    CompatReport report;
    const CompatibleSet set = remesh_compatible(inputs, set_names, options, &report);
    for (int i = 0; i < set.num_objects(); ++i) write_mesh(set_dir / (set_names[i] + ".obj"), set.mesh(i));
    write_set_glb(set_dir / "set.glb", set);
    write_file_atomically(set_dir / "report.json", compat_report_json(report).dump(2) + "\n");
    std::printf("3. compatible set (grid %s: %d vertices) -> %s/{*.obj, set.glb, report.json}\n", report.grid.c_str(),
                report.vertices, set_dir.string().c_str());
    std::printf("   %-13s %10s %9s %9s\n", "object", "Hausdorff", "RMS", "normals");
    for (const CompatInputReport& r : report.inputs)
      std::printf("   %-13s %9.3f%% %8.3f%% %8.1f°\n", r.name.c_str(), 100 * r.hausdorff, 100 * r.rms,
                  r.max_normal_deviation_deg);

    std::printf("done in %.1f s; %s\n", seconds_since(start),
                failures == 0 ? "all shapes as expected (torus: genus 1, the error case)" : "SOME SHAPES FAILED VALIDATION");
    if (failures) throw Error("demo: " + std::to_string(failures) + " shape(s) failed validation");
    result = kOk;
  });
}

}  // namespace mm::cli
