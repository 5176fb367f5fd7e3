// The animated glTF: re-read independently (GLB chunks by hand, JSON by nlohmann_json, the
// sampler by the glTF 2.0 spec's formulas) it gives the weights of Animation::coefficients; the
// geometry re-reads through read_set_glb (tinygltf).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "glb_reader.h"
#include "multimorph/blend/blend.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/io/anim_gltf.h"
#include "multimorph/io/set_gltf.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace mm {
namespace {

using test::floats;
using test::Glb;
using test::read_glb;
using test::sample;

CompatibleSet make_set() {
  const TriMesh base = test::grid_torus(12, 8);
  std::vector<TriMesh> meshes(4, base);
  for (int v = 0; v < base.num_vertices(); ++v) {
    meshes[1].positions[v].z() += 0.5 + 0.01 * v;
    meshes[2].positions[v].x() *= 1.5;
  }
  for (int v = 0; v < 3; ++v) meshes[3].positions[v].y() += 0.3;  // local: stored sparse
  return make_compatible_set(meshes, {"base", "up", "wide", "bump"});
}

fs::path temp(const std::string& name) {
  const fs::path dir = mm::test::scratch_root("anim_gltf");
  fs::create_directories(dir);
  return dir / name;
}

Animation make_animation(Interpolation kind, BlendMode mode, int base = 0) {
  Animation a(4, {.interpolation = kind, .mode = mode, .base = base});
  a.add_key(0.0, std::vector<double>{1, 0, 0, 0});
  a.add_key(0.7, std::vector<double>{0.2, 0.8, 0.3, 0});
  a.add_key(1.5, std::vector<double>{0.1, 0.4, 1.2, 0.5});
  a.add_key(3.0, std::vector<double>{0.5, 0, 0.2, 1});
  return a;
}

const double kTimes[] = {-1.0, 0.0, 0.1, 0.35, 0.7, 0.71, 1.0, 1.49, 1.5, 2.2, 2.999, 3.0, 5.0};

TEST(AnimGltf, SamplerReproducesEvaluateInExactModes) {
  for (Interpolation kind : {Interpolation::linear, Interpolation::step, Interpolation::cubic})
    for (BlendMode mode : {BlendMode::relative, BlendMode::mean})
      for (int base : {0, 2}) {
        const Animation a = make_animation(kind, mode, base);
        const fs::path path = temp("exact.glb");
        write_animation_glb(path, make_set(), weight_track(a));
        const Glb g = read_glb(path);
        EXPECT_FALSE(g.doc["animations"][0]["extras"]["multimorph"]["resampled"].get<bool>());
        EXPECT_EQ(floats(g, g.doc["animations"][0]["samplers"][0]["input"]).size(), 4u);  // the keys, nothing more
        for (double t : kTimes) {
          // STEP right at a key: float32 times may fall on either side; compare off the keys.
          if (kind == Interpolation::step && (t == 0.7 || t == 1.5)) continue;
          const auto want = target_weights(a.coefficients(t), base);
          const auto got = sample(g, t);
          ASSERT_EQ(got.size(), 3u);
          for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(got[j], want[j], 2e-6)
                << to_string(kind) << " " << to_string(mode) << " base " << base << " t " << t;
        }
      }
}

TEST(AnimGltf, AverageWithEqualKeySumsStaysExact) {
  Animation a(4, {.interpolation = Interpolation::cubic, .mode = BlendMode::average});
  a.add_point_key(0.0, {0.0, 1.0});
  a.add_point_key(1.0, {0.3, 0.1});
  a.add_point_key(2.0, {-0.2, -0.4});
  const WeightTrack track = weight_track(a);
  EXPECT_FALSE(track.resampled);
  EXPECT_EQ(track.interpolation, Interpolation::cubic);
  const fs::path path = temp("avg_exact.glb");
  write_animation_glb(path, make_set(), weight_track(a));
  const Glb g = read_glb(path);
  for (double t : {0.0, 0.3, 0.5, 1.2, 1.9})
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(sample(g, t)[j], target_weights(a.coefficients(t), 0)[j], 2e-6);
}

TEST(AnimGltf, AverageIsResampledAtTheFrameRate) {
  for (Interpolation kind : {Interpolation::linear, Interpolation::cubic}) {
    const Animation a = make_animation(kind, BlendMode::average);
    const WeightTrack track = weight_track(a, 24.0);
    EXPECT_TRUE(track.resampled);
    EXPECT_EQ(track.interpolation, Interpolation::linear);
    // Every frame and every key time is a sample.
    EXPECT_EQ(track.times.size(), 3u * 24 + 1 + 1);  // 1.5 s is frame 36
    const fs::path path = temp("avg.glb");
    write_animation_glb(path, make_set(), track);
    const Glb g = read_glb(path);
    for (double t : track.times)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(sample(g, t)[j], target_weights(a.coefficients(t), 0)[j], 2e-6) << t;
    for (double t : {0.01, 1.234, 2.5})  // between samples: close (linear between frames)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(sample(g, t)[j], target_weights(a.coefficients(t), 0)[j], 1e-2) << t;
  }
  // Step keys are exact in average mode too.
  EXPECT_FALSE(weight_track(make_animation(Interpolation::step, BlendMode::average)).resampled);
}

TEST(AnimGltf, GeometryNormalsNamesAndSparseTargets) {
  const CompatibleSet set = make_set();
  const Animation a = make_animation(Interpolation::linear, BlendMode::relative);
  const fs::path path = temp("geometry.glb");
  write_animation_glb(path, set, weight_track(a));

  const CompatibleSet back = read_set_glb(path);  // tinygltf
  EXPECT_EQ(back.names, set.names);
  ASSERT_EQ(back.num_objects(), 4);
  EXPECT_EQ(back.triangles, set.triangles);
  for (int i = 0; i < 4; ++i)
    for (int v = 0; v < set.num_vertices(); ++v) EXPECT_NEAR((back.shapes[i][v] - set.shapes[i][v]).norm(), 0.0, 1e-6);

  const Glb g = read_glb(path);
  const json& prim = g.doc["meshes"][0]["primitives"][0];
  EXPECT_EQ(g.doc["meshes"][0]["extras"]["targetNames"], json({"up", "wide", "bump"}));
  EXPECT_EQ(g.doc["animations"][0]["channels"][0]["target"]["path"], "weights");
  ASSERT_EQ(prim["targets"].size(), 3u);
  EXPECT_FALSE(g.doc["accessors"][prim["targets"][0]["POSITION"].get<int>()].contains("sparse"));
  EXPECT_TRUE(g.doc["accessors"][prim["targets"][2]["POSITION"].get<int>()].contains("sparse"));
  for (const json& t : prim["targets"]) EXPECT_TRUE(g.doc["accessors"][t["POSITION"].get<int>()].contains("min"));

  const std::vector<float> n0 = floats(g, prim["attributes"]["NORMAL"]);
  const auto want0 = vertex_normals(set.mesh(0));
  for (int i = 1; i < 4; ++i) {
    const std::vector<float> d = floats(g, prim["targets"][i - 1]["NORMAL"]);
    const auto want = vertex_normals(set.mesh(i));
    for (int v = 0; v < set.num_vertices(); ++v)
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(n0[3 * v + k], want0[v][k], 1e-6);
        EXPECT_NEAR(n0[3 * v + k] + d[3 * v + k], want[v][k], 1e-6);
      }
  }
  // A viewer's blend with the sampled weights is our blend.
  for (double t : {0.35, 1.2, 2.5}) {
    const auto w = sample(g, t);
    const auto want = blend_positions(set, a.evaluate(t), a.blend_options());
    for (int v = 0; v < set.num_vertices(); ++v) {
      Vec3 p = back.shapes[0][v];
      for (int j = 0; j < 3; ++j) p += w[j] * (back.shapes[j + 1][v] - back.shapes[0][v]);
      EXPECT_NEAR((p - want[v]).norm(), 0.0, 1e-5);
    }
  }
}

TEST(AnimGltf, RefusesWhatCannotBeExported) {
  const CompatibleSet set = make_set();
  Animation one(4);
  one.add_key(0.0, std::vector<double>{1, 0, 0, 0});
  EXPECT_THROW((void)weight_track(one), InvalidInput);  // one key
  Animation three(3);
  three.add_key(0.0, std::vector<double>{1, 0, 0});
  three.add_key(1.0, std::vector<double>{0, 1, 0});
  EXPECT_THROW(write_animation_glb(temp("x.glb"), set, weight_track(three)), InvalidInput);  // wrong count
  EXPECT_THROW((void)weight_track(make_animation(Interpolation::linear, BlendMode::relative), 0.0), InvalidInput);
  Animation close(4);
  close.add_key(1.0, std::vector<double>{1, 0, 0, 0});
  close.add_key(1.0 + 1e-12, std::vector<double>{0, 1, 0, 0});
  EXPECT_THROW((void)weight_track(close), InvalidInput);  // one time in float32
  EXPECT_FALSE(fs::exists(temp("x.glb")));
}

TEST(AnimGltf, EncodedBytesAreTheFileBytes) {
  const CompatibleSet set = make_set();
  for (BlendMode mode : {BlendMode::relative, BlendMode::average}) {
    const WeightTrack track = weight_track(make_animation(Interpolation::cubic, mode));
    const fs::path path = temp("encoded.glb");
    write_animation_glb(path, set, track);
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(encode_animation_glb(set, track), file);
  }
  WeightTrack cut = weight_track(make_animation(Interpolation::linear, BlendMode::relative));
  cut.values.pop_back();
  EXPECT_THROW((void)encode_animation_glb(set, cut), InvalidInput);
}

}  // namespace
}  // namespace mm
