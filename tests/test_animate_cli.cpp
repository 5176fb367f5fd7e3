// End-to-end tests of `multimorph animate`: glTF export, frames, settings conversion, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "ffmpeg_tools.h"
#include "glb_reader.h"
#include "multimorph/anim/settings.h"
#include "multimorph/blend/blend.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/settings_file.h"
#include "multimorph/render/video.h"
#include "rigid_shapes.h"
#include "scratch_dir.h"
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
  d.dir = mm::test::scratch_root("animate_cli") / name;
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

// --method rigid: every frame is the library's rigid blend; glTF (linear morph targets) is refused.
TEST(AnimateCli, RigidFramesAreTheLibrarysRigidBlend) {
  const Dir d = make_dir("rigid_frames");
  write_text(d.dir / "keys.xml", kKeysXml);
  const CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --fps 10 --frames " +
                              d.q("frames") + " --format ply --method rigid");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(", rigid"), std::string::npos) << r.out;
  Animation a = read_settings(d.dir / "keys.xml");
  a.set_method(BlendMethod::rigid);
  const CompatibleSet set = read_set_glb(d.dir / "set.glb");
  const TriMesh frame = read_mesh(d.dir / "frames" / "frame_0004.ply");
  const auto want = blend_positions(set, a.evaluate(0.4), a.blend_options());
  const auto linear = blend_positions(set, a.evaluate(0.4), {});
  double apart = 0;
  for (int v = 0; v < frame.num_vertices(); ++v) {
    EXPECT_NEAR((frame.positions[v] - want[v]).norm(), 0.0, 1e-12);
    apart = std::max(apart, (want[v] - linear[v]).norm());
  }
  EXPECT_GT(apart, 1e-4);
}

// A set of `meshes` (one connectivity) written as DIR/set.glb.
fs::path write_shapes(const std::string& name, const std::vector<TriMesh>& meshes,
                      const std::vector<std::string>& names) {
  const fs::path dir = mm::test::scratch_root("animate_cli") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_set_glb(dir / "set.glb", make_compatible_set(meshes, names));
  return dir;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// The "at most X % of the diagonal" of animate's bake line, as a fraction; -1 when absent.
double reported_distance(const std::string& out) {
  const std::size_t at = out.find("; at most ");
  return at == std::string::npos ? -1.0 : 0.01 * std::stod(out.substr(at + 10));
}

// The glTF played at t the way a client plays it (tests/glb_reader.h's sampler, then base +
// Σ weight × delta) against the frame animate wrote for t: the largest vertex distance over the diagonal.
double glb_vs_frame(const fs::path& glb, const fs::path& frame, double t) {
  const CompatibleSet objects = read_set_glb(glb);
  const std::vector<double> w = sample(read_glb(glb), t);
  const TriMesh want = read_mesh(frame);
  double worst = 0;
  for (int v = 0; v < objects.num_vertices(); ++v) {
    Vec3 x = objects.shapes[0][v];
    for (std::size_t j = 0; j < w.size(); ++j) x += w[j] * (objects.shapes[j + 1][v] - objects.shapes[0][v]);
    worst = std::max(worst, (x - want.positions[v]).norm());
  }
  return worst / bounding_box(want).diagonal();
}

const char* kTurnKeys = R"(<multimorph-animation version="1" objects="2" method="rigid">
  <key time="0" weights="0,0"/><key time="1" weights="0,1"/><key time="2" weights="0,0.25"/></multimorph-animation>)";

// -o of a rigid animation: baked into morph targets that a client plays within the distance the
// command reports (≤ 0.1 % by default) of the frames it writes, exactly at the keys; --bake 1
// (the keys alone) is far off.
TEST(AnimateCli, RigidGlbIsBakedWithinTheReportedDistanceOfTheFrames) {
  const TriMesh t = test::tube(21, 12);
  const fs::path dir = write_shapes("rigid_bake", {t, test::turned(t, 90)}, {"straight", "turned"});
  write_text(dir / "keys.xml", kTurnKeys);
  const std::string base = "animate " + q(dir / "set.glb") + " --keys " + q(dir / "keys.xml") + " --fps 20 ";
  const CliResult r = run_cli(base + "-o " + q(dir / "anim.glb") + " --frames " + q(dir / "frames"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("baked the rigid path: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chosen to stay within 0.1 % of the diagonal"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("glTF LINEAR sampler"), std::string::npos) << r.out;
  const double reported = reported_distance(r.out);
  ASSERT_GT(reported, 0) << r.out;
  EXPECT_LE(reported, 1e-3);
  const CompatibleSet objects = read_set_glb(dir / "anim.glb");
  EXPECT_GT(objects.num_objects(), 4);  // the base and more samples than keys
  EXPECT_EQ(objects.names[0], "straight");
  EXPECT_EQ(objects.names[1], "rigid_0000");
  double worst = 0;
  for (int f = 0; f <= 40; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.obj", f);
    const double d = glb_vs_frame(dir / "anim.glb", dir / "frames" / name, f / 20.0);
    worst = std::max(worst, d);
    if (f % 20 == 0) EXPECT_LT(d, 1e-6) << f;  // the keys are samples: float32 positions only
  }
  EXPECT_LE(worst, 1.01 * reported + 1e-6) << r.out;
  EXPECT_LE(worst, 1e-3);
  // --bake 1: the keys alone, the straight lines between the key shapes.
  const CliResult one = run_cli(base + "-o " + q(dir / "one.glb") + " --bake 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("3 samples (1 per key interval)"), std::string::npos) << one.out;
  EXPECT_GT(reported_distance(one.out), 10 * reported) << one.out;
  EXPECT_GT(glb_vs_frame(dir / "one.glb", dir / "frames" / "frame_0010.obj", 0.5), 1e-2);
}

// --inbetween-path smooth: frames pass through each in-between at its weight and bend between
// them; -o bakes the curve (the set's own targets, one weight key per sample) within the report.
TEST(AnimateCli, SmoothInbetweenPathIsBaked) {
  const TriMesh t = test::tube(21, 12);
  const fs::path dir = write_shapes("smooth_bake", {t, test::knight(t, 90), test::knight(t, 30), test::knight(t, 60)},
                                    {"straight", "knight90", "knight30", "knight60"});
  write_text(dir / "keys.xml", R"(<multimorph-animation version="1" objects="4" inbetween-path="smooth">
  <inbetween object="2" target="1" weight="0.25"/>
  <key time="0" weights="0,0,0,0"/><key time="1" weights="0,1,0,0"/></multimorph-animation>)");
  const std::string base = "animate " + q(dir / "set.glb") + " --keys " + q(dir / "keys.xml") +
                           " --inbetween knight60=knight90@0.75 --fps 20 ";
  const CliResult r = run_cli(base + "-o " + q(dir / "anim.glb") + " --frames " + q(dir / "frames") +
                              " --save-settings " + q(dir / "used.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 in-betweens (smooth path)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("baked the smooth in-between path: "), std::string::npos) << r.out;
  EXPECT_NE(slurp(dir / "used.json").find("\"inbetween_path\": \"smooth\""), std::string::npos);
  const CompatibleSet set = read_set_glb(dir / "set.glb");
  const auto distance = [&](const TriMesh& m, int object) {
    double worst = 0;
    for (int v = 0; v < m.num_vertices(); ++v) worst = std::max(worst, (m.positions[v] - set.shapes[object][v]).norm());
    return worst / bounding_box(set.mesh(0)).diagonal();
  };
  EXPECT_LT(distance(read_mesh(dir / "frames" / "frame_0005.obj"), 2), 1e-12);  // t = 0.25: knight30
  EXPECT_LT(distance(read_mesh(dir / "frames" / "frame_0015.obj"), 3), 1e-12);  // t = 0.75: knight60
  const CompatibleSet objects = read_set_glb(dir / "anim.glb");
  EXPECT_EQ(objects.names, set.names);  // the set's own targets
  const double reported = reported_distance(r.out);
  ASSERT_GT(reported, 0) << r.out;
  EXPECT_LE(reported, 1e-3);
  double worst = 0;
  for (int f = 0; f <= 20; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.obj", f);
    worst = std::max(worst, glb_vs_frame(dir / "anim.glb", dir / "frames" / name, f / 20.0));
  }
  EXPECT_LE(worst, 1.01 * reported + 1e-6) << r.out;
  // The linear path's frames differ between the in-betweens.
  const CliResult lin = run_cli(base + "--inbetween-path linear --frames " + q(dir / "linear"));
  ASSERT_EQ(lin.exit_code, 0) << lin.err;
  const TriMesh a = read_mesh(dir / "frames" / "frame_0010.obj"), b = read_mesh(dir / "linear" / "frame_0010.obj");
  double apart = 0;
  for (int v = 0; v < a.num_vertices(); ++v) apart = std::max(apart, (a.positions[v] - b.positions[v]).norm());
  EXPECT_GT(apart / bounding_box(a).diagonal(), 1e-3);
}

// --bake where it means nothing, or out of range: one line, exit 2, no file.
TEST(AnimateCli, BakeErrorsExitTwoAndWriteNothing) {
  const TriMesh t = test::tube(9, 6);
  const fs::path dir = write_shapes("bake_errors", {t, test::turned(t, 90)}, {"straight", "turned"});
  write_text(dir / "keys.xml", kTurnKeys);
  const std::string base = "animate " + q(dir / "set.glb") + " --keys " + q(dir / "keys.xml") + " ";
  const std::string out = " -o " + q(dir / "anim.glb");
  for (const std::string& bad :
       {std::string("--bake 0") + out, std::string("--bake -3") + out, std::string("--bake 4 --method linear") + out,
        std::string("--bake 4 --interpolation step") + out, std::string("--bake 4000") + out,
        std::string("--bake 4 --frames ") + q(dir / "frames"), std::string("--inbetween-path curvy") + out}) {
    const CliResult r = run_cli(base + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "anim.glb")) << bad;
    EXPECT_FALSE(fs::exists(dir / "frames")) << bad;
  }
  const CliResult linear = run_cli(base + "--bake 4 --method linear" + out);
  EXPECT_NE(linear.err.find("plays exactly in glTF"), std::string::npos) << linear.err;
  // A step rigid animation: its keys exactly.
  const CliResult step = run_cli(base + "--interpolation step" + out);
  ASSERT_EQ(step.exit_code, 0) << step.err;
  EXPECT_NE(step.out.find("3 samples at the keys (step keys: exact)"), std::string::npos) << step.out;
  EXPECT_NE(step.out.find("glTF STEP sampler"), std::string::npos) << step.out;
}

// --inbetween: every frame follows the target's path through its in-between (the frame at the
// in-between's weight is the in-between), and so does the glTF export.
TEST(AnimateCli, InbetweenFramesFollowThePath) {
  const Dir d = make_dir("inbetween_frames");
  write_text(d.dir / "keys.xml", R"(<multimorph-animation version="1" objects="3">
  <key time="0" weights="0,0,0"/><key time="1" weights="0,1,0"/></multimorph-animation>)");
  const CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --fps 10 --frames " +
                              d.q("frames") + " --format ply --inbetween obj2=obj1@0.4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh at = read_mesh(d.dir / "frames" / "frame_0004.ply");  // t = 0.4: weight 0.4 on obj1
  double worst = 0;
  for (int v = 0; v < at.num_vertices(); ++v) worst = std::max(worst, (at.positions[v] - d.set.shapes[2][v]).norm());
  EXPECT_LT(worst, 1e-6);  // the PLY frames hold float32
  // glTF: obj2 is a plain morph target, and the track gets a key at 0.4 s where obj2's weight is 1.
  const CliResult glb = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") +
                                " --inbetween obj2=obj1@0.4 -o " + d.q("a.glb"));
  ASSERT_EQ(glb.exit_code, 0) << glb.err;
  EXPECT_NE(glb.out.find("3 samples, 1 at in-betweens' weights, exact"), std::string::npos) << glb.out;
  EXPECT_EQ(read_set_glb(d.dir / "a.glb").num_objects(), 3);
}

TEST(AnimateCli, ConvertsXmlToJson) {
  const Dir d = make_dir("convert");
  write_text(d.dir / "keys.xml", kKeysXml);
  const CliResult r =
      run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --save-settings " + d.q("keys.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Animation x = read_settings(d.dir / "keys.xml"), j = read_settings(d.dir / "keys.json");
  EXPECT_EQ(format_settings(x, SettingsFormat::xml), format_settings(j, SettingsFormat::xml));
}

TEST(AnimateCli, SettingsReusedOnAnotherSetOfTheSameCount) {
  const Dir a = make_dir("reuse_a"), b = make_dir("reuse_b");
  write_text(a.dir / "keys.xml", kKeysXml);
  for (const Dir* d : {&a, &b}) {
    const CliResult r =
        run_cli("animate " + d->q("set.glb") + " --keys " + a.q("keys.xml") + " -o " + d->q("anim.glb"));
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

  write_text(d.dir / "one.json",
             R"({"multimorph_animation": 1, "objects": 4, "keys": [{"time": 0, "weights": [1, 0, 0, 0]}]})");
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

// A key 10⁹ s away in average mode (key sums that differ, so the track is resampled): the glTF
// costs what the curve needs; frames and videos are refused by their frame limit, before any file.
TEST(AnimateCli, AKeyFarAwayIsBoundedWork) {
  const Dir d = make_dir("far_key");
  write_text(d.dir / "huge.json", R"({"multimorph_animation": 1, "objects": 3, "mode": "average", "keys": [
      {"time": 0, "weights": [1, 0, 0]}, {"time": 1e9, "weights": [0, 2, 1]}]})");
  CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("huge.json") + " -o " + d.q("anim.glb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("resampled"), std::string::npos) << r.out;
  const CompatibleSet back = read_set_glb(d.dir / "anim.glb");
  EXPECT_EQ(back.num_objects(), 3);
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("huge.json") + " --frames " + d.q("frames"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frames"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "frames"));
}

// Files in `dir` whose name starts with `prefix` (a leftover temporary file would be ".v.mp4.tmp-...").
int files_starting(const fs::path& dir, const std::string& prefix) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0;
  return n;
}

TEST(AnimateCli, VideoAndGifHaveOneFramePerFrameTime) {
  if (!find_program("ffmpeg") || !find_program("ffprobe")) GTEST_SKIP() << "ffmpeg not installed (scripts/setup.sh)";
  const Dir d = make_dir("video");
  write_text(d.dir / "keys.xml", kKeysXml);  // 0 s to 1 s
  CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --fps 12 --size 96x64 --video " +
                        d.q("v.mp4") + " --gif " + d.q("v.gif"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("13 frames"), std::string::npos) << r.out;
  EXPECT_EQ(probed_frames(d.dir / "v.mp4"), 13);  // round(1 s x 12 fps) + 1
  EXPECT_EQ(probed_frames(d.dir / "v.gif"), 13);
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar when stderr is not a terminal

  // --fps 7.5 over 1 s: 7.5 rounds to 8 intervals, 9 frames.
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --fps 7.5 --size 64x48 --video " +
              d.q("w.mp4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(probed_frames(d.dir / "w.mp4"), 9);
}

TEST(AnimateCli, OddVideoSizeIsRefusedBeforeAnyWork) {
  const Dir d = make_dir("odd");
  write_text(d.dir / "keys.xml", kKeysXml);
  CliResult r =
      run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --size 97x64 --video " + d.q("v.mp4"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("even width and height, e.g. 98x64"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "v.mp4"));
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --video " + d.q("v.gif"));
  EXPECT_EQ(r.exit_code, 2);  // --video is MP4; a GIF is --gif
  if (!find_program("ffmpeg")) return;
  // A GIF has no such limit.
  r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --fps 5 --size 97x63 --gif " +
              d.q("v.gif"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(AnimateCli, FailingFfmpegLeavesNoOutputAndExitsThree) {
  const Dir d = make_dir("ffmpeg_fails");
  write_text(d.dir / "keys.xml", kKeysXml);
  const fs::path bin = d.dir / "bin";
  fs::create_directories(bin);
  fake_ffmpeg(bin, "for a; do last=$a; done; printf partial > \"$last\"; echo 'fake ffmpeg: no encoder' >&2; exit 1");
  const ScopedPath path(bin.string() + ":/usr/bin:/bin");
  const CliResult r =
      run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --size 64x48 --video " + d.q("v.mp4"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("ffmpeg failed (exit 1): fake ffmpeg: no encoder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "v.mp4"));
  EXPECT_EQ(files_starting(d.dir, ".v.mp4"), 0);
}

TEST(AnimateCli, MissingFfmpegSaysHowToInstallIt) {
  const Dir d = make_dir("ffmpeg_missing");
  write_text(d.dir / "keys.xml", kKeysXml);
  const ScopedPath path((d.dir / "empty").string());
  const CliResult r = run_cli("animate " + d.q("set.glb") + " --keys " + d.q("keys.xml") + " --video " + d.q("v.mp4"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("ffmpeg not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scripts/setup.sh"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "v.mp4"));
}

}  // namespace
}  // namespace mm::test
