// The thesis's remesh study redone: each shape remeshed on UV, icosahedral, octahedral and adaptive
// grids exactly as `compat` remeshes it (make_compatible on that one shape: the map compat uses for
// that grid, creases followed, folds repaired), with the Hausdorff and RMS distance of the remesh to
// the shape as % of its bounding-box diagonal. Prints a Markdown table.
//   bench_remesh_study [CGAL_MESH.off ...]
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/shapes/shapes.h"

int main(int argc, char** argv) {
  struct Input {
    std::string name;
    mm::TriMesh mesh;
  };
  std::vector<Input> inputs;
  for (const char* name : {"capsule", "cone", "cube", "bowling_pin", "hose", "sphere"})
    inputs.push_back({name, mm::make_shape(name, {.resolution = 48})});
  for (int i = 1; i < argc; ++i)
    inputs.push_back({std::filesystem::path(argv[i]).stem().string(), mm::read_mesh(argv[i])});
  const std::vector<std::string> grids = {"uv:10x10",
                                          "uv:20x20",
                                          "uv:50x50",
                                          "uv:100x100",
                                          "ico:5",
                                          "octa:100",
                                          "adaptive:0.005,max=50000",
                                          "adaptive:0.002,max=50000"};

  std::printf("| shape (faces) | ");
  for (const auto& g : grids) std::printf("%s | ", g.c_str());
  std::printf("\n|---|");
  for (size_t i = 0; i < grids.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const Input& in : inputs) {
    std::printf("| %s (%d) | ", in.name.c_str(), in.mesh.num_faces());
    for (const std::string& g : grids) {
      mm::CompatOptions options;
      options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec(g)};
      const mm::CompatResult r = mm::make_compatible({in.mesh}, {in.name}, options);
      std::printf("%.3f / %.4f (%d v) | ", 100 * r.report.inputs[0].hausdorff, 100 * r.report.inputs[0].rms,
                  r.set.num_vertices());
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::printf("\nEach cell: Hausdorff %% / RMS %% of the bounding-box diagonal (grid vertices).\n");
  return 0;
}
