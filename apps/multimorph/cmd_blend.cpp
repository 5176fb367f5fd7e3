// multimorph blend SET.glb|MESH... [--mode relative|average|mean] [--base NAME] [--base-weight-counts]
//   (--weights W | --polygon X,Y [--coords K] [--clamp] | --tetra X,Y,Z | --polyhedron X,Y,Z
//    | --csv FILE --row K --columns a,b,c) [--mask NAME=FILE]... [--crease DEG | --no-normals] -o OUT
#include <cstdio>

#include "cli.h"
#include "multimorph/blend/blend.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"
#include "set_input.h"

namespace mm::cli {

namespace fs = std::filesystem;

void add_blend_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    WeightArgs weights;
    double crease = kDefaultCreaseDeg;
    bool no_normals = false;
    std::string output;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("blend", "Blend a compatible set by weights (relative, average or mean) and write the result");
  cmd->add_option("inputs", opt->inputs, "A set file (.glb from 'compat') or compatible mesh files (one connectivity)")
      ->required();
  add_weight_options(*cmd, opt->weights);
  auto* crease = cmd->add_option("--crease", opt->crease,
                                 "Output normals: sharp across edges bent by more than DEG degrees, smooth elsewhere")
                     ->check(CLI::Range(0.0, 180.0))
                     ->capture_default_str();
  cmd->add_flag("--no-normals", opt->no_normals, "Write positions and triangles only")->excludes(crease);
  cmd->add_option("-o,--output", opt->output, "Output mesh file (any writable format, from the extension)")->required();

  cmd->callback([opt, &result] {
    std::vector<fs::path> inputs(opt->inputs.begin(), opt->inputs.end());
    for (const fs::path& f : opt->weights.files()) inputs.push_back(f);
    refuse_overwriting_inputs(opt->output, inputs);
    check_output_file(opt->output);

    const CompatibleSet set = load_set(opt->inputs);
    const BlendOptions bo = blend_options(opt->weights, set);
    const std::vector<double> weights = resolve_weights(opt->weights, set, bo, false);
    print_weights(opt->weights, set, bo, weights);
    const TriMesh mesh =
        write_blend(opt->output, set, weights, bo, opt->no_normals ? std::nullopt : std::optional(opt->crease));
    std::printf("wrote %s (%d vertices, %d faces)\n", opt->output.c_str(), mesh.num_vertices(), mesh.num_faces());
    result = kOk;
  });
}

}  // namespace mm::cli
