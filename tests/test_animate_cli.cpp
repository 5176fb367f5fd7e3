// End-to-end tests of `multimorph animate`: glTF export, frames, settings conversion, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "multimorph/anim/settings.h"
#include "multimorph/blend/blend.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/set_gltf.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace mm::test {
namespace {

struct Dir {
  fs::path dir;
  CompatibleSet set;
  [[nodiscard]] std::string q(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
};

Dir make_dir(const std::string& name, int objects = 3) {
  Dir d;
  d.dir = fs::temp_directory_path() / ("mm_animate_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d.dir);
  fs::create_directories(d.dir);
  const TriMesh base = grid_torus(10, 6);
  std::vector<TriMesh> meshes(objects, base);
  std::vector<std::string> names;
  for (int i = 0; i < objects; ++i) {
    for (Vec3& p : meshes[i].positions) p.z() += 0.2 * i * p.x();
    names.push_back("obj" + std::to_string(i));
  }
  d.set = make_compatible_set(meshes, names);
  write_set_glb(d.dir / "set.glb", d.set);
  return d;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kKeysXml = R"(<multimorph-animation version="1" objects="3" interpolation="cubic">
  <key time="0" weights="1,0,0"/>
  <key time="0.5" point="0.2,0.1"/>
  <key time="1" weights="0,0.5,1"/>
</multimorph-animation>
)";

TEST(AnimateCli, WritesAnAnimatedGlb) {
  const Dir d = make_dir("glb");
  write_text(d.dir / "keys.xml", kKeysXml);
  const CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " -o " + d.q("anim.glb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("CUBICSPLINE"), std::string::npos) << r.out;
  const CompatibleSet back = read_set_glb(d.dir / "anim.glb");
  EXPECT_EQ(back.names, d.set.names);
  EXPECT_EQ(back.num_vertices(), d.set.num_vertices());
}

TEST(AnimateCli, FramesMatchTheLibraryBlend) {
  const Dir d = make_dir("frames");
  write_text(d.dir / "keys.xml", kKeysXml);
  const CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --fps 10 --frames " +
                              d.q("frames") + " --format ply --mode average");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int count = 0;
  for (const auto& e : fs::directory_iterator(d.dir / "frames")) count += e.path().extension() == ".ply";
  EXPECT_EQ(count, 11);  // 0, 0.1, ..., 1.0 s
  Animation a = read_settings(d.dir / "keys.xml");
  a.set_mode(BlendMode::average);
  const CompatibleSet set = read_set_glb(d.dir / "set.glb");
  const TriMesh frame = read_mesh(d.dir / "frames" / "frame_0003.ply");
  const auto want = blend_positions(set, a.evaluate(0.3), a.blend_options());
  ASSERT_EQ(frame.num_vertices(), set.num_vertices());
  for (int v = 0; v < frame.num_vertices(); ++v) EXPECT_NEAR((frame.positions[v] - want[v]).norm(), 0.0, 1e-12);
}

TEST(AnimateCli, ConvertsXmlToJson) {
  const Dir d = make_dir("convert");
  write_text(d.dir / "keys.xml", kKeysXml);
  const CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --save-settings " + d.q("keys.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Animation x = read_settings(d.dir / "keys.xml"), j = read_settings(d.dir / "keys.json");
  EXPECT_EQ(format_settings(x, SettingsFormat::xml), format_settings(j, SettingsFormat::xml));
}

TEST(AnimateCli, SettingsReusedOnAnotherSetOfTheSameCount) {
  const Dir a = make_dir("reuse_a"), b = make_dir("reuse_b");
  write_text(a.dir / "keys.xml", kKeysXml);
  for (const Dir* d : {&a, &b}) {
    const CliResult r = run_cli("animate " + d->q("set.glb") + " --keys " + a.q("keys.xml") + " -o " + d->q("anim.glb"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
}

TEST(AnimateCli, ErrorsHaveDocumentedExitCodes) {
  const Dir d = make_dir("errors", 4);
  write_text(d.dir / "keys.xml", kKeysXml);  // for 3 objects
  CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " -o " + d.q("anim.glb"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("settings for 3 objects, the set has 4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "anim.glb"));

  write_text(d.dir / "dup.json", R"({"multimorph_animation": 1, "objects": 4, "keys": [
      {"time": 0, "weights": [1, 0, 0, 0]}, {"time": 0, "weights": [0, 1, 0, 0]}]})");
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("dup.json") + " -o " + d.q("anim.glb"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("exists already"), std::string::npos) << r.err;

  write_text(d.dir / "one.json", R"({"multimorph_animation": 1, "objects": 4, "keys": [{"time": 0, "weights": [1, 0, 0, 0]}]})");
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("one.json") + " -o " + d.q("anim.glb"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("two keys"), std::string::npos) << r.err;

  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("missing.xml") + " -o " + d.q("anim.glb"));
  EXPECT_EQ(r.exit_code, 3);
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml"));
  EXPECT_EQ(r.exit_code, 2);  // nothing to write
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " -o " + d.q("anim.obj"));
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace mm::test
