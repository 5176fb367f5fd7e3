// multimorph shapes [NAME...] [--resolution R] [--format EXT] -o DIR
#include <cstdio>

#include "cli.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/shapes/shapes.h"

namespace mm::cli {

void add_shapes_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> names;
    int resolution = ShapeOptions{}.resolution;
    std::string format = "obj";
    std::string dir;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("shapes", "Write the built-in test shapes (closed genus-0 meshes made in code)");
  std::string names_help = "Shapes to write (default: all). Known:";
  for (const std::string& n : shape_names()) names_help += " " + n;
  cmd->add_option("names", opt->names, names_help);
  cmd->add_option("-r,--resolution", opt->resolution,
                  "About the number of edges along the shape's largest side (cube: grid per face; hose: segments "
                  "around the tube)")
      ->capture_default_str();
  cmd->add_option("-f,--format", opt->format, "Output format (file extension)")->capture_default_str();
  cmd->add_option("-o,--output", opt->dir, "Output directory (created if missing)")->required();
  cmd->callback([opt, &result] {
    const std::vector<std::string> names = opt->names.empty() ? shape_names() : opt->names;
    make_output_dir(opt->dir);
    for (const std::string& name : names) {
      const TriMesh mesh = make_shape(name, {.resolution = opt->resolution});
      const std::filesystem::path out = std::filesystem::path(opt->dir) / (name + "." + opt->format);
      write_mesh(out, mesh);
      const MeshReport r = analyze(mesh);
      std::printf("%-13s %8d vertices %8d faces  genus %d  %s -> %s\n", name.c_str(), r.num_vertices, r.num_faces,
                  r.genus, r.morphable() ? "usable" : "not usable", out.string().c_str());
    }
    result = kOk;
  });
}

}  // namespace mm::cli
