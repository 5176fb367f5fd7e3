// multimorph demo [-o DIR] [-r R] [-g GRID]: the whole pipeline on the built-in shapes, from the
// shapes to blends, pictures, an animation and a video, then a summary of every file it wrote.
#include <chrono>
#include <cstdio>
#include <map>

#include "cli.h"
#include "json_reports.h"
#include "multimorph/anim/keyframes.h"
#include "multimorph/anim/settings.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/anim_gltf.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/settings_file.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/render/contact_sheet.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"
#include "multimorph/render/video.h"
#include "multimorph/shapes/shapes.h"
#include "progress_bar.h"

namespace mm::cli {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f %%", 100 * fraction);
  return buf;
}

// What the demo wrote, for the summary: a file, or a directory of `count` files.
struct Written {
  fs::path path;
  std::string what;
  int count = 0;  // > 0: a directory
};

// A compatible set of the thesis's studies, with its quality report.
struct StudySet {
  std::string name;
  std::vector<std::string> objects;
  CompatibleSet set;
  CompatReport report;
};

// The remesh study's make_compatible call: one shape on one grid, as `compat` remeshes it.
CompatResult study_remesh(const TriMesh& mesh, const std::string& name, const std::string& grid) {
  CompatOptions options;
  options.method = RemeshOptions{.grid = parse_grid_spec(grid)};
  return make_compatible({mesh}, {name}, options);
}

// One shape and its remeshes on a few grids (make_compatible on that one shape), each with its
// distance to the shape; each remesh is also written to DIR/NAME-GRID.obj ("ico:4" -> "ico4").
std::vector<LabelledTile> remesh_row(const std::string& name, const TriMesh& mesh,
                                     const std::vector<std::string>& grids, const fs::path& dir,
                                     std::vector<std::string>& lines) {
  std::vector<LabelledTile> row;
  row.push_back({mesh, {name, "original", std::to_string(mesh.num_faces()) + " faces"}});
  for (const std::string& g : grids) {
    const CompatResult r = study_remesh(mesh, name, g);
    const CompatInputReport& q = r.report.inputs[0];
    const std::string label = g.substr(0, g.find(','));  // "adaptive:0.003,max=..." -> "adaptive:0.003"
    std::string file = name + "-" + label + ".obj";
    std::erase_if(file, [](char c) { return c == ':'; });
    write_mesh(dir / file, r.set.mesh(0));
    lines.push_back(name + " on " + label + ": " + std::to_string(r.set.num_vertices()) + " vertices, Hausdorff " +
                    percent(q.hausdorff) + ", RMS " + percent(q.rms));
    row.push_back({r.set.mesh(0),
                   {label, std::to_string(r.set.num_vertices()) + " vertices", "Hausdorff " + percent(q.hausdorff)}});
  }
  return row;
}

}  // namespace

void add_demo_command(CLI::App& app, int& result) {
  struct Options {
    std::string dir = "multimorph-demo";
    int resolution = 24;
    std::string grid = "adaptive:0.003,max=30000";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("demo",
                                     "Run the pipeline on the built-in shapes (maps, compatible sets, blends, "
                                     "pictures, animation, video) and say what was written");
  cmd->add_option("-o,--output", opt->dir, "Output directory")->capture_default_str();
  cmd->add_option("-r,--resolution", opt->resolution, "Resolution of the built-in shapes")->capture_default_str();
  cmd->add_option("-g,--grid", opt->grid, "Grid of the compatible sets and of the remesh study's adaptive column")
      ->capture_default_str();
  cmd->callback([opt, &result] {
    const auto start = std::chrono::steady_clock::now();
    Stopwatch step;
    const fs::path root = opt->dir;
    const fs::path shapes_dir = root / "shapes", maps_dir = root / "maps", compat_dir = root / "compat",
                   blends_dir = root / "blends", anim_dir = root / "animation";
    for (const auto& d : {shapes_dir, maps_dir, compat_dir, blends_dir, anim_dir}) make_output_dir(d);
    ProgressBar bar;
    std::vector<Written> written;

    // 1. Shapes, written and read back: the file is what a user gets. 2. Their sphere maps.
    std::printf("1. built-in shapes at resolution %d -> %s/\n", opt->resolution, shapes_dir.string().c_str());
    std::printf("   %-13s %8s %8s %6s  %-10s %11s %8s\n", "shape", "vertices", "faces", "genus", "verdict",
                "map |log A|", "map s");
    int failures = 0, maps = 0;
    std::map<std::string, TriMesh> shapes;
    for (const std::string& name : shape_names()) {
      const fs::path file = shapes_dir / (name + ".obj");
      write_mesh(file, make_shape(name, {.resolution = opt->resolution}));
      TriMesh mesh = read_mesh(file);
      const MeshReport r = analyze(mesh);
      const bool expected = name == "torus" ? (!r.morphable() && r.genus == 1) : r.morphable();
      if (!expected) ++failures;
      std::string map_text = "-", seconds_text = "-";
      if (r.morphable()) {
        SphereMapOptions map_options;
        map_options.progress = bar.callback();
        SphereMap map = sphere_map(mesh, map_options);
        write_mesh(maps_dir / (name + ".obj"), TriMesh{map.directions, mesh.triangles});
        ++maps;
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
      shapes[name] = std::move(mesh);
    }
    written.push_back({shapes_dir, "the built-in shapes", static_cast<int>(shapes.size())});
    written.push_back({maps_dir, "their sphere maps (bijective, checked exactly; the torus has none)", maps});
    std::printf("2. sphere maps -> %s/ (%.1f s for steps 1-2)\n", maps_dir.string().c_str(), step.lap());

    // 3. The compatible sets of the thesis's examples.
    std::vector<StudySet> studies = {{"cgc", {"cube", "letter_g", "cylinder"}, {}, {}},
                                     {"mbw", {"mushroom", "bowling_pin", "wine_glass"}, {}, {}}};
    std::printf("3. compatible sets on grid %s -> %s/\n", opt->grid.c_str(), compat_dir.string().c_str());
    std::printf("   %-5s %-13s %10s %9s %9s\n", "set", "object", "Hausdorff", "RMS", "normals");
    for (StudySet& s : studies) {
      std::vector<TriMesh> inputs;
      for (const std::string& n : s.objects) inputs.push_back(shapes.at(n));
      CompatOptions options;
      options.method = RemeshOptions{.grid = parse_grid_spec(opt->grid)};
      options.progress = bar.callback();
      CompatResult made = make_compatible(inputs, s.objects, options);
      s.set = std::move(made.set);
      s.report = std::move(made.report);
      const fs::path dir = compat_dir / s.name;
      make_output_dir(dir);
      for (int i = 0; i < s.set.num_objects(); ++i) write_mesh(dir / (s.objects[i] + ".obj"), s.set.mesh(i));
      write_set_glb(dir / "set.glb", s.set);
      write_file_atomically(dir / "report.json", compat_report_json(s.report).dump(2) + "\n");
      written.push_back(
          {dir, "the compatible " + s.name + " set: its objects (OBJ), set.glb, report.json", s.set.num_objects() + 2});
      for (const CompatInputReport& r : s.report.inputs)
        std::printf("   %-5s %-13s %9.3f%% %8.3f%% %8.1f°\n", s.name.c_str(), r.name.c_str(), 100 * r.hausdorff,
                    100 * r.rms, r.max_normal_deviation_deg);
    }
    std::printf("   (%d and %d vertices, %.1f s)\n", studies[0].report.vertices, studies[1].report.vertices,
                step.lap());

    // 4. Blends at the thesis's example weights, each as a mesh and a picture.
    struct Example {
      const StudySet* study;
      std::string file, what;
      BlendMode mode;
      std::vector<double> weights;
    };
    const std::vector<Example> examples = {
        {&studies[0],
         "cgc_25_25_50",
         "cube 25 % + letter_g 25 % + cylinder 50 % (average)",
         BlendMode::average,
         {0.25, 0.25, 0.5}},
        {&studies[0],
         "cgc_100_100_100",
         "cube 100 % + letter_g 100 % + cylinder 100 % (relative to the cube)",
         BlendMode::relative,
         {1, 1, 1}},
        {&studies[1], "mbw_centre", "mushroom + bowling_pin + wine_glass at the triangle's centre (average)",
         BlendMode::average, polygon_weights(3, {0, 0}).weights},
    };
    RenderOptions still{.width = 640, .height = 480};
    std::printf("4. blends -> %s/\n", blends_dir.string().c_str());
    for (const Example& e : examples) {
      BlendOptions bo;
      bo.mode = e.mode;
      const TriMesh mesh = blend(e.study->set, e.weights, bo);
      write_mesh(blends_dir / (e.file + ".obj"), mesh);
      write_png(blends_dir / (e.file + ".png"), render(mesh, still));
      written.push_back({blends_dir / (e.file + ".obj"), e.what});
      written.push_back({blends_dir / (e.file + ".png"),
                         "its picture, " + std::to_string(still.width) + "x" + std::to_string(still.height)});
      std::printf("   %-16s %s\n", e.file.c_str(), e.what.c_str());
    }

    // 5. The polygon contact sheet of the second set: its whole morphing space at a glance.
    SheetOptions sheet_options;
    sheet_options.tile = {.width = 160, .height = 160};
    sheet_options.blend.mode = BlendMode::average;
    const Image sheet = polygon_sheet(studies[1].set, sheet_options);
    write_png(root / "mbw_sheet.png", sheet);
    written.push_back({root / "mbw_sheet.png", "contact sheet of the mbw triangle, 5x5 tiles, " +
                                                   std::to_string(sheet.width) + "x" + std::to_string(sheet.height)});
    std::printf("   and the contact sheet %s (%.1f s for steps 4-5)\n", (root / "mbw_sheet.png").string().c_str(),
                step.lap());

    // 6. An animation of the first set: cube -> G -> cylinder -> cube, as glTF and as a video.
    Animation anim(3,
                   {.interpolation = Interpolation::linear, .mode = BlendMode::average, .names = studies[0].objects});
    anim.add_key(0.0, std::vector<double>{1, 0, 0});
    anim.add_key(1.0, std::vector<double>{0, 1, 0});
    anim.add_key(2.0, std::vector<double>{0, 0, 1});
    anim.add_key(3.0, std::vector<double>{1, 0, 0});
    write_settings(anim_dir / "keys.json", anim);
    write_animation_glb(anim_dir / "cgc.glb", studies[0].set, weight_track(anim));
    written.push_back({anim_dir / "keys.json", "the animation's keys (multimorph animate --keys)"});
    written.push_back({anim_dir / "cgc.glb", "animated glTF: cube -> letter_g -> cylinder -> cube in 3 s"});
    std::printf("6. animation -> %s/{keys.json, cgc.glb", anim_dir.string().c_str());
    std::string video_line;
    if (find_program("ffmpeg")) {
      const fs::path video = anim_dir / "cgc.mp4";
      Stopwatch watch;
      const VideoReport r =
          write_animation_video(video, studies[0].set, anim,
                                {.render = {.width = 480, .height = 360}, .fps = 30, .progress = bar.callback()});
      const double total = watch.lap();
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "%d frames at 30 fps, 480x360, H.264; %.2f s (render %.2f s, waiting for ffmpeg %.2f s)", r.frames,
                    total, r.box_seconds + r.render_seconds, r.ffmpeg_seconds);
      video_line = buf;
      written.push_back({video, "video: " + video_line});
      std::printf(", cgc.mp4}: %s\n", video_line.c_str());
    } else {
      std::printf("}: video skipped: ffmpeg not found (apt-get install ffmpeg; scripts/setup.sh installs it)\n");
    }

    // 7. The remesh study as a picture: two shapes the thesis's remeshing failed on, each beside
    //    its remeshes on a uniform, an icosahedral and the adaptive grid, with their errors.
    std::vector<std::string> study_lines;
    std::vector<std::vector<LabelledTile>> rows;
    const std::vector<std::string> grids = {"uv:20x20", "ico:4", opt->grid};
    const fs::path study_dir = root / "remesh_study";
    make_output_dir(study_dir);
    for (const std::string& name : {std::string("bowling_pin"), std::string("hose")})
      rows.push_back(remesh_row(name, shapes.at(name), grids, study_dir, study_lines));
    written.push_back({study_dir, "the study's remeshes, as compat makes them", static_cast<int>(2 * grids.size())});
    SheetOptions study_options;
    const Image study = labelled_sheet(rows, study_options);
    write_png(root / "remesh_study.png", study);
    written.push_back(
        {root / "remesh_study.png", "the remesh study: original and remeshes side by side with their error, " +
                                        std::to_string(study.width) + "x" + std::to_string(study.height)});
    std::printf("7. remesh study -> %s (%.1f s for steps 6-7)\n", (root / "remesh_study.png").string().c_str(),
                step.lap());
    for (const std::string& line : study_lines) std::printf("   %s\n", line.c_str());

    // The summary: every file written, and the quality of the sets.
    std::printf("\nsummary (%.1f s in all):\n", seconds_since(start));
    for (const Written& w : written) {
      if (w.count > 0)
        std::printf("  wrote %s/ (%d files: %s)\n", w.path.string().c_str(), w.count, w.what.c_str());
      else
        std::printf("  wrote %s (%s)\n", w.path.string().c_str(), w.what.c_str());
    }
    std::printf("  quality, remesh vs input in %% of the bounding-box diagonal (compat/*/report.json):\n");
    for (const StudySet& s : studies)
      for (const CompatInputReport& r : s.report.inputs)
        std::printf("    %-5s %-13s Hausdorff %6.3f %%  RMS %6.3f %%  max normal deviation %5.1f°\n", s.name.c_str(),
                    r.name.c_str(), 100 * r.hausdorff, 100 * r.rms, r.max_normal_deviation_deg);
    if (video_line.empty()) std::printf("  no video: ffmpeg not found\n");

    std::printf(
        "done in %.1f s; %s\n", seconds_since(start),
        failures == 0 ? "all shapes as expected (torus: genus 1, the error case)" : "SOME SHAPES FAILED VALIDATION");
    if (failures) throw Error("demo: " + std::to_string(failures) + " shape(s) failed validation");
    result = kOk;
  });
}

}  // namespace mm::cli
