// Animate a compatible set through its objects and export the animation as a glTF binary with
// morph targets (plays in Blender, three.js and any glTF viewer), plus its settings file.
// Usage: example_animate_export OUT_DIR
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
  const std::vector<std::string> names = {"capsule", "letter_g", "cylinder"};
  for (const std::string& name : names) meshes.push_back(mm::make_shape(name, {.resolution = 12}));
  mm::CompatOptions options;
  options.method = mm::RemeshOptions{.grid = mm::parse_grid_spec("ico:4")};
  const mm::CompatibleSet set = mm::make_compatible(meshes, names, options).set;

  // A cubic path through the three objects and back, in average mode.
  mm::Animation animation(set.num_objects(),
                          {.interpolation = mm::Interpolation::cubic, .mode = mm::BlendMode::average});
  animation.add_key(0.0, std::vector<double>{1, 0, 0});
  animation.add_key(1.0, std::vector<double>{0, 1, 0});
  animation.add_key(2.0, std::vector<double>{0, 0, 1});
  animation.add_key(3.0, std::vector<double>{1, 0, 0});
  const mm::WeightTrack track = mm::weight_track(animation, 30.0);
  mm::write_animation_glb(out / "anim.glb", set, track);
  mm::write_settings(out / "anim.json", animation);
  std::printf("%zu samples (%s); wrote %s and %s\n", track.times.size(), track.resampled ? "resampled" : "exact",
              (out / "anim.glb").c_str(), (out / "anim.json").c_str());
  return 0;
} catch (const mm::Error& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
