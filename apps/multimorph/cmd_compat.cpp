// multimorph compat A B C ... -o DIR [--method remesh|overlay] [--grid G] [--align auto|none] [--landmarks FILE] [--format EXT] [--normalize]
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include "cli.h"
#include "json_reports.h"
#include "multimorph/compat/compatible_remesh.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/measure/distance.h"
#include "progress_bar.h"

namespace mm::cli {
namespace {

// Landmarks file: {"name or file stem": [vertex index or [x, y, z], ...], ...}, or an array of
// lists in input order. A point is replaced by the nearest vertex of the closest face.
std::vector<std::vector<int>> read_landmarks(const std::filesystem::path& file, const std::vector<std::string>& names,
                                             const std::vector<TriMesh>& meshes) {
  std::ifstream in(file);
  if (!in) throw IoError(file.string() + ": cannot open landmarks file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(file.string() + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  std::vector<std::vector<int>> out(names.size());
  auto entry = [&](size_t i) -> const nlohmann::json& {
    if (j.is_array()) {
      if (i >= j.size()) throw IoError(file.string() + ": no landmark list for input " + std::to_string(i + 1));
      return j[i];
    }
    if (!j.is_object() || !j.contains(names[i])) throw IoError(file.string() + ": no landmarks for '" + names[i] + "'");
    return j[names[i]];
  };
  for (size_t i = 0; i < names.size(); ++i) {
    const nlohmann::json& list = entry(i);
    if (!list.is_array()) throw IoError(file.string() + ": landmarks of '" + names[i] + "' must be a list");
    std::unique_ptr<ClosestPointQuery> query;
    for (const auto& item : list) {
      if (item.is_number_integer()) {
        const int v = item.get<int>();
        if (v < 0 || v >= meshes[i].num_vertices())
          throw IoError(file.string() + ": '" + names[i] + "' has no vertex " + std::to_string(v));
        out[i].push_back(v);
      } else if (item.is_array() && item.size() == 3 && item[0].is_number() && item[1].is_number() && item[2].is_number()) {
        if (!query) query = std::make_unique<ClosestPointQuery>(meshes[i]);
        const Vec3 p(item[0].get<double>(), item[1].get<double>(), item[2].get<double>());
        const auto hit = query->closest(p);
        int best = meshes[i].triangles[hit.face][0];
        for (int v : meshes[i].triangles[hit.face])
          if ((meshes[i].positions[v] - p).norm() < (meshes[i].positions[best] - p).norm()) best = v;
        out[i].push_back(best);
      } else {
        throw IoError(file.string() + ": a landmark must be a vertex index or [x, y, z]");
      }
    }
  }
  return out;
}

}  // namespace

void add_compat_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    std::string dir;
    std::string method = "remesh";
    std::string grid = CompatOptions{}.grid;
    std::string align = "auto";
    std::string landmarks;
    std::string format = "obj";
    int simplify = 0;
    bool normalize = false;
    bool no_measure = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("compat", "Make meshes compatible: one connectivity, vertex-to-vertex correspondence");
  cmd->add_option("inputs", opt->inputs, "Two or more closed genus-0 meshes")->required()->expected(2, -1);
  cmd->add_option("-o,--output", opt->dir, "Output directory: one mesh per input, set.glb, report.json")->required();
  cmd->add_option("-m,--method", opt->method,
                  "remesh: every input resampled on a common sphere grid (compact, approximate); overlay: the "
                  "supermesh of all maps (exact, sharp edges kept, larger)")
      ->check(CLI::IsMember({"remesh", "overlay"}))->capture_default_str();
  cmd->add_option("--simplify", opt->simplify,
                  "overlay: simplify the supermesh to about this many vertices, bounding the error in all shapes at once")
      ->check(CLI::Range(4, std::numeric_limits<int>::max()));
  cmd->add_option("-g,--grid", opt->grid, "Sphere grid: uv:NxM, ico:L, octa:N or adaptive:EPS[,max=V]")->capture_default_str();
  cmd->add_option("--align", opt->align,
                  "Map alignment: auto (shapes as they stand, about their centroids), principal (principal frames: "
                  "inputs in arbitrary orientations) or none")
      ->check(CLI::IsMember({"auto", "principal", "none"}))->capture_default_str();
  cmd->add_option("--landmarks", opt->landmarks, "JSON file of corresponding landmarks per input");
  cmd->add_option("-f,--format", opt->format, "Format of the per-input meshes (file extension)")->capture_default_str();
  cmd->add_flag("--normalize", opt->normalize, "Centre each output and scale it to bounding-box diagonal 1");
  cmd->add_flag("--no-measure", opt->no_measure, "Skip the quality report's distances (faster)");
  cmd->callback([opt, &result] {
    const std::filesystem::path dir = opt->dir;
    std::vector<std::filesystem::path> paths(opt->inputs.begin(), opt->inputs.end());
    const std::vector<std::string> names = object_names(paths);
    // Check every output path before any work: never overwrite an input.
    for (size_t i = 0; i < paths.size(); ++i) refuse_overwriting_inputs(dir / (names[i] + "." + opt->format), paths);
    refuse_overwriting_inputs(dir / "set.glb", paths);
    refuse_overwriting_inputs(dir / "report.json", paths);
    if (std::find(writable_formats().begin(), writable_formats().end(), opt->format) == writable_formats().end())
      throw InvalidInput("--format " + opt->format + ": not a writable format");

    std::vector<TriMesh> meshes;
    for (const auto& p : paths) meshes.push_back(load_morph_input(p));
    CompatOptions options;
    options.grid = opt->grid;
    options.align = opt->align == "none" ? AlignMode::None : opt->align == "principal" ? AlignMode::Principal : AlignMode::Auto;
    options.normalize = opt->normalize;
    if (opt->simplify > 0) {
      if (opt->method != "overlay") throw InvalidInput("--simplify applies to --method overlay");
      options.simplify = {.target_vertices = opt->simplify, .max_error = std::numeric_limits<double>::infinity()};
    }
    options.measure = !opt->no_measure;
    if (!opt->landmarks.empty()) options.landmarks = read_landmarks(opt->landmarks, names, meshes);
    ProgressBar bar;
    options.progress = bar.callback();
    CompatReport report;
    const CompatibleSet set = opt->method == "overlay" ? overlay_compatible(meshes, names, options, &report)
                                                       : remesh_compatible(meshes, names, options, &report);

    std::filesystem::create_directories(dir);
    for (int i = 0; i < set.num_objects(); ++i) write_mesh(dir / (names[i] + "." + opt->format), set.mesh(i));
    write_set_glb(dir / "set.glb", set);
    write_file_atomically(dir / "report.json", compat_report_json(report).dump(2) + "\n");

    std::printf("compatible set: %d objects, %d vertices, %d faces each (%s %s)\n", set.num_objects(),
                set.num_vertices(), static_cast<int>(set.triangles.size()),
                report.method == "overlay" ? "supermesh," : "grid", report.method == "overlay" ? "exact" : report.grid.c_str());
    for (size_t p = 0; p < report.passes.size(); ++p) {
      std::printf("  overlay pass %zu: %d merge(s), %d crossings, supermesh vertices", p + 1, report.passes[p].merges,
                  report.passes[p].crossings);
      for (int v : report.passes[p].vertices) std::printf(" %d", v);
      std::printf(" (%.2f s)\n", report.passes[p].seconds);
    }
    if (report.simplify.vertices_before > 0)
      std::printf("  simplified: %d -> %d vertices\n", report.simplify.vertices_before, report.simplify.vertices_after);
    std::printf("  %-16s %9s %9s %10s %9s %9s %9s %11s\n", "object", "in verts", "in faces", "map |log A|", "Hausdorff", "RMS",
                "normals", "folded area");
    for (const CompatInputReport& r : report.inputs) {
      if (options.measure)
        std::printf("  %-16s %9d %9d %10.3f %8.3f%% %8.3f%% %7.1f° %10.4f%%\n", r.name.c_str(), r.input_vertices, r.input_faces,
                    r.sphere_map.mean_log_area_ratio, 100 * r.hausdorff, 100 * r.rms, r.max_normal_deviation_deg,
                    100 * r.folded_area_fraction);
      else
        std::printf("  %-16s %9d %9d %10.3f\n", r.name.c_str(), r.input_vertices, r.input_faces, r.sphere_map.mean_log_area_ratio);
    }
    if (!report.grid_reached_tolerance)
      std::printf("  note: the adaptive grid hit its vertex limit before every input was within tolerance "
                  "(worst %.3f%%)\n", 100 * report.grid_worst_error);
    std::printf("wrote %s/{%s...}.%s, set.glb, report.json\n", dir.string().c_str(), names[0].c_str(), opt->format.c_str());
    result = kOk;
  });
}

void add_distance_command(CLI::App& app, int& result) {
  struct Options {
    std::string a, b;
    bool json = false;
    int samples = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("distance", "Hausdorff and RMS distance between two surfaces (Metro-style sampling)");
  cmd->add_option("a", opt->a, "First mesh")->required();
  cmd->add_option("b", opt->b, "Second mesh")->required();
  cmd->add_option("--samples", opt->samples, "Face samples per mesh (default: 10 per face, at least 100k)");
  cmd->add_flag("--json", opt->json, "Print JSON");
  cmd->callback([opt, &result] {
    const TriMesh a = load_mesh(opt->a), b = load_mesh(opt->b);
    for (const auto& [mesh, name] : {std::pair{&a, &opt->a}, {&b, &opt->b}})
      for (const Vec3& p : mesh->positions)
        if (!p.allFinite()) throw TopologyError(*name + ": NaN or infinite coordinates");
    const SurfaceDistance d = surface_distance(a, b, {.face_samples = opt->samples});
    const double diag = bounding_box(a).diagonal();
    if (opt->json) {
      nlohmann::json j = {{"a", opt->a}, {"b", opt->b}, {"diagonal_a", diag},
                          {"hausdorff", d.hausdorff()}, {"rms", d.rms()},
                          {"a_to_b", {{"max", d.a_to_b.max}, {"mean", d.a_to_b.mean}, {"rms", d.a_to_b.rms}, {"samples", d.a_to_b.samples}}},
                          {"b_to_a", {{"max", d.b_to_a.max}, {"mean", d.b_to_a.mean}, {"rms", d.b_to_a.rms}, {"samples", d.b_to_a.samples}}}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("Hausdorff %.6g (%.4f%% of A's diagonal), RMS %.6g (%.4f%%)\n", d.hausdorff(), 100 * d.hausdorff() / diag,
                  d.rms(), 100 * d.rms() / diag);
      std::printf("  A->B: max %.6g, mean %.6g, RMS %.6g (%d samples)\n", d.a_to_b.max, d.a_to_b.mean, d.a_to_b.rms, d.a_to_b.samples);
      std::printf("  B->A: max %.6g, mean %.6g, RMS %.6g (%d samples)\n", d.b_to_a.max, d.b_to_a.mean, d.b_to_a.rms, d.b_to_a.samples);
    }
    result = kOk;
  });
}

}  // namespace mm::cli
