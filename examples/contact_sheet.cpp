// Render the morphing space of four objects as a contact sheet: a 5 × 5 grid over the square,
// each tile the blend at its centre, labelled with its weights. Usage: example_contact_sheet OUT_DIR
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/multimorph.h"

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  std::vector<mm::TriMesh> meshes;
  const std::vector<std::string> names = {"cube", "sphere", "cone", "mushroom"};
  for (const std::string& name : names) meshes.push_back(mm::make_shape(name, {.resolution = 12}));
  mm::CompatOptions options;
  options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec("ico:4")};
  const mm::CompatibleSet set = mm::make_compatible(meshes, names, options).set;

  const mm::Image sheet = mm::polygon_sheet(set, {.tile = {.width = 128, .height = 128}, .grid = 5});
  mm::write_png(out / "sheet.png", sheet);
  std::printf("%dx%d sheet of %d objects; wrote %s\n", sheet.width, sheet.height, set.num_objects(),
              (out / "sheet.png").c_str());
  return 0;
} catch (const mm::Error& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
