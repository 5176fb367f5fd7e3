// Read three meshes, make them compatible, blend them at a point of the morphing triangle, write
// the blend. Usage: example_compatible_blend [A B C] OUT_DIR (no meshes: built-in shapes).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/multimorph.h"

int main(int argc, char** argv) try {
  if (argc != 2 && argc != 5) {
    std::fprintf(stderr, "usage: %s [A B C] OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[argc - 1];
  std::filesystem::create_directories(out);
  std::vector<mm::TriMesh> meshes;
  std::vector<std::string> names;
  if (argc == 5) {
    for (int i = 1; i <= 3; ++i) {
      meshes.push_back(mm::read_mesh(argv[i]));
      names.push_back(std::filesystem::path(argv[i]).stem().string());
    }
  } else {
    for (const char* name : {"cube", "sphere", "cone"}) {
      meshes.push_back(mm::make_shape(name, {.resolution = 12}));
      names.push_back(name);
    }
  }

  // compat's defaults, on an icosphere grid of 2562 vertices.
  mm::CompatOptions options;
  options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec("ico:4")};
  const auto [set, report] = mm::make_compatible(meshes, names, options);
  mm::write_set_glb(out / "set.glb", set);

  // 30 % of the first, 20 % of the second, 50 % of the third: barycentric coordinates of the
  // point 0.3 q0 + 0.2 q1 + 0.5 q2 of the triangle of three objects (Wachspress: exact on a triangle).
  const std::vector<mm::Vec2> q = mm::morphing_polygon(3);
  const mm::Vec2 point = 0.3 * q[0] + 0.2 * q[1] + 0.5 * q[2];
  const mm::SpaceWeights<mm::Vec2> w = mm::polygon_weights(3, point);
  const mm::TriMesh blend = mm::blend(set, w.weights, {.mode = mm::BlendMode::average});
  mm::write_mesh(out / "blend.obj", blend);
  std::printf("%d objects of %d vertices; weights %.2f %.2f %.2f; wrote %s\n", set.num_objects(), set.num_vertices(),
              w.weights[0], w.weights[1], w.weights[2], (out / "blend.obj").c_str());
  return 0;
} catch (const mm::Error& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
