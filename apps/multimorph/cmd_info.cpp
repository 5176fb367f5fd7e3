// multimorph info FILE... [--json] [--weld EPS] [--check]
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli.h"
#include "multimorph/core/validate.h"
#include "multimorph/core/weld.h"
#include "multimorph/io/read_mesh.h"

namespace mm::cli {
namespace {

nlohmann::json to_json(const std::string& file, const ReadInfo& read, const MeshReport& r) {
  nlohmann::json j;
  j["file"] = file;
  j["format"] = read.format;
  if (!read.encoding.empty()) j["encoding"] = read.encoding;
  j["meshes_merged"] = read.meshes_merged;
  j["welded_vertices"] = read.welded_vertices;
  j["vertices"] = r.num_vertices;
  j["faces"] = r.num_faces;
  j["edges"] = r.num_edges;
  j["bounding_box"] = {{"min", {r.box.min.x(), r.box.min.y(), r.box.min.z()}},
                       {"max", {r.box.max.x(), r.box.max.y(), r.box.max.z()}},
                       {"diagonal", r.box.diagonal()}};
  j["closed"] = r.closed();
  j["manifold"] = r.manifold();
  j["components"] = r.components;
  j["genus"] = r.genus;
  j["euler_characteristic"] = r.euler_characteristic;
  j["boundary_edges"] = r.boundary_edges;
  j["boundary_loops"] = r.boundary_loops;
  j["nonmanifold_edges"] = r.nonmanifold_edges;
  j["nonmanifold_vertices"] = r.nonmanifold_vertices;
  j["consistently_oriented"] = r.consistently_oriented;
  j["orientable"] = r.orientable;
  j["degenerate_faces"] = r.degenerate_faces;
  j["duplicate_faces"] = r.duplicate_faces;
  j["nonfinite_vertices"] = r.nonfinite_vertices;
  j["unused_vertices"] = r.unused_vertices;
  j["invalid_faces"] = r.invalid_faces;
  j["area"] = r.area;
  j["volume"] = r.volume;
  j["usable"] = r.morphable();
  j["blockers"] = r.blockers();
  j["warnings"] = r.warnings();
  return j;
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

void print_text(const std::string& file, const ReadInfo& read, const MeshReport& r) {
  std::printf("%s (%s", file.c_str(), read.format.c_str());
  if (!read.encoding.empty()) std::printf(" %s", read.encoding.c_str());
  if (read.meshes_merged > 1) std::printf(", %d meshes merged", read.meshes_merged);
  if (read.welded_vertices > 0) std::printf(", %d vertices welded", read.welded_vertices);
  std::printf(")\n");
  std::printf("  vertices %d, faces %d, edges %d\n", r.num_vertices, r.num_faces, r.num_edges);
  std::printf("  box [%.6g %.6g %.6g] .. [%.6g %.6g %.6g], diagonal %.6g\n", r.box.min.x(), r.box.min.y(),
              r.box.min.z(), r.box.max.x(), r.box.max.y(), r.box.max.z(), r.box.diagonal());
  std::printf("  closed %s, manifold %s, components %d, genus %s, consistently oriented %s\n",
              yes_no(r.closed()).c_str(), yes_no(r.manifold()).c_str(), r.components,
              r.genus >= 0 ? std::to_string(r.genus).c_str() : "undefined", yes_no(r.consistently_oriented).c_str());
  std::printf("  boundary edges %d (%d loops), non-manifold edges %d, non-manifold vertices %d\n", r.boundary_edges,
              r.boundary_loops, r.nonmanifold_edges, r.nonmanifold_vertices);
  std::printf("  degenerate faces %d, duplicate faces %d, non-finite vertices %d, unused vertices %d\n",
              r.degenerate_faces, r.duplicate_faces, r.nonfinite_vertices, r.unused_vertices);
  std::printf("  area %.6g, volume %.6g\n", r.area, r.volume);
  const auto blockers = r.blockers();
  std::string verdict = blockers.empty() ? "usable for morphing" : "not usable for morphing: ";
  for (size_t i = 0; i < blockers.size(); ++i) verdict += (i ? "; " : "") + blockers[i];
  const auto warnings = r.warnings();
  if (!warnings.empty()) {
    verdict += " (note: ";
    for (size_t i = 0; i < warnings.size(); ++i) verdict += (i ? "; " : "") + warnings[i];
    verdict += ")";
  }
  std::printf("  verdict: %s\n", verdict.c_str());
}

}  // namespace

void add_info_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> files;
    bool json = false;
    bool check = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("info", "Report counts, bounding box, topology and whether each mesh can be morphed");
  cmd->add_option("files", opt->files, "Mesh files (any readable format)")->required();
  cmd->add_flag("--json", opt->json, "Print a JSON array instead of text");
  cmd->add_flag("--check", opt->check, "Exit with code 4 unless every mesh is usable for morphing");
  cmd->callback([opt, &result] {
    nlohmann::json all = nlohmann::json::array();
    int code = kOk;
    for (const std::string& file : opt->files) {
      try {
        ReadInfo read;
        TriMesh mesh = read_mesh(file, &read, read_options());
        const MeshReport report = analyze(mesh);
        if (opt->json)
          all.push_back(to_json(file, read, report));
        else
          print_text(file, read, report);
        if (opt->check && !report.morphable() && code == kOk) code = kUnsuitable;
      } catch (...) {
        std::string message;
        const int c = classify_exception(message);
        std::cerr << "multimorph: " << message << "\n";
        if (opt->json) all.push_back({{"file", file}, {"error", message}, {"usable", false}});
        if (code == kOk || code == kUnsuitable) code = c;
      }
    }
    if (opt->json) std::cout << all.dump(2) << "\n";
    result = code;
  });
}

}  // namespace mm::cli
