// multimorph compat A B C ... -o DIR [--format EXT] [the options of compat_options.h]
// multimorph distance A B [--samples N] [--json]
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "compat_options.h"
#include "json_reports.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/measure/distance.h"

namespace mm::cli {

namespace {

// The files a previous compat wrote into `dir` (its report.json's "files"): plain names only, so that
// a hand-edited manifest cannot reach outside the folder.
std::vector<std::string> previous_outputs(const std::filesystem::path& dir) {
  std::ifstream in(dir / "report.json");
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  std::vector<std::string> out;
  if (!old.is_object() || !old.contains("files") || !old["files"].is_array()) return out;
  for (const nlohmann::json& f : old["files"])
    if (f.is_string()) {
      const std::string name = f.get<std::string>();
      if (!name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos) out.push_back(name);
    }
  return out;
}

}  // namespace

void add_compat_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    std::string dir;
    std::string format = "obj";
    CompatArgs compat;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("compat", "Make meshes compatible: one connectivity, vertex-to-vertex correspondence");
  cmd->add_option("inputs", opt->inputs, "Two or more closed genus-0 meshes")->required()->expected(2, -1);
  cmd->add_option("-o,--output", opt->dir, "Output directory: one mesh per input, set.glb, report.json")->required();
  add_compat_options(*cmd, opt->compat);
  cmd->add_option("-f,--format", opt->format, "Format of the per-input meshes (file extension)")->capture_default_str();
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
    check_output_dir(dir);

    const CompatRun run = run_compat(opt->compat, paths);
    const CompatibleSet& set = run.set;
    make_output_dir(dir);
    const std::vector<std::string> before = previous_outputs(dir);
    std::vector<std::string> files;
    for (int i = 0; i < set.num_objects(); ++i) {
      files.push_back(names[i] + "." + opt->format);
      write_mesh(dir / files.back(), set.mesh(i));
    }
    write_set_glb(dir / "set.glb", set);
    files.insert(files.end(), {"set.glb", "report.json"});
    nlohmann::json report = compat_report_json(run.report);
    report["files"] = files;
    write_file_atomically(dir / "report.json", report.dump(2) + "\n");
    // A rerun into the same folder leaves no mesh of the previous run beside the new ones.
    for (const std::string& old : before)
      if (std::find(files.begin(), files.end(), old) == files.end()) std::filesystem::remove(dir / old);
    print_compat_report(set, run.report, !opt->compat.no_measure);
    std::printf("wrote %s/{%s...}.%s, set.glb, report.json\n", dir.string().c_str(), names[0].c_str(),
                opt->format.c_str());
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
  CLI::App* cmd =
      app.add_subcommand("distance", "Hausdorff and RMS distance between two surfaces (Metro-style sampling)");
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
      nlohmann::json j = {
          {"a", opt->a},
          {"b", opt->b},
          {"diagonal_a", diag},
          {"hausdorff", d.hausdorff()},
          {"rms", d.rms()},
          {"a_to_b",
           {{"max", d.a_to_b.max}, {"mean", d.a_to_b.mean}, {"rms", d.a_to_b.rms}, {"samples", d.a_to_b.samples}}},
          {"b_to_a",
           {{"max", d.b_to_a.max}, {"mean", d.b_to_a.mean}, {"rms", d.b_to_a.rms}, {"samples", d.b_to_a.samples}}}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("Hausdorff %.6g (%.4f%% of A's diagonal), RMS %.6g (%.4f%%)\n", d.hausdorff(),
                  100 * d.hausdorff() / diag, d.rms(), 100 * d.rms() / diag);
      std::printf("  A->B: max %.6g, mean %.6g, RMS %.6g (%d samples)\n", d.a_to_b.max, d.a_to_b.mean, d.a_to_b.rms,
                  d.a_to_b.samples);
      std::printf("  B->A: max %.6g, mean %.6g, RMS %.6g (%d samples)\n", d.b_to_a.max, d.b_to_a.mean, d.b_to_a.rms,
                  d.b_to_a.samples);
    }
    result = kOk;
  });
}

}  // namespace mm::cli
