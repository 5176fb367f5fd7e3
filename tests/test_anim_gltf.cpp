// The animated glTF: re-read independently (GLB chunks by hand, JSON by nlohmann_json, the
// sampler by the glTF 2.0 spec's formulas) it gives the weights of Animation::coefficients; the
// geometry re-reads through read_set_glb (tinygltf).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

struct Glb {
  json doc;
  std::string bin;
};

Glb read_glb(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto u32 = [&](std::size_t at) {
    std::uint32_t x;
    std::memcpy(&x, bytes.data() + at, 4);
    return x;
  };
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), bytes.size());
  const std::uint32_t json_len = u32(12);
  EXPECT_EQ(bytes.substr(16, 4), "JSON");
  EXPECT_EQ(json_len % 4, 0u);
  Glb g;
  g.doc = json::parse(bytes.substr(20, json_len));
  const std::size_t bin_at = 20 + json_len;
  EXPECT_EQ(bytes.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  g.bin = bytes.substr(bin_at + 8, u32(bin_at));
  EXPECT_EQ(g.bin.size(), g.doc["buffers"][0]["byteLength"].get<std::size_t>());
  return g;
}

std::vector<float> floats(const Glb& g, int accessor) {
  const json& a = g.doc["accessors"][accessor];
  EXPECT_EQ(a["componentType"], 5126);
  const int width = a["type"] == "SCALAR" ? 1 : 3;
  std::vector<float> out(width * a["count"].get<std::size_t>(), 0.0f);
  if (a.contains("bufferView")) {
    const json& v = g.doc["bufferViews"][a["bufferView"].get<int>()];
    EXPECT_GE(v["byteLength"].get<std::size_t>(), out.size() * 4);
    std::memcpy(out.data(), g.bin.data() + v["byteOffset"].get<std::size_t>(), out.size() * 4);
  }
  if (a.contains("sparse")) {
    const json& s = a["sparse"];
    const std::size_t n = s["count"];
    const json& iv = g.doc["bufferViews"][s["indices"]["bufferView"].get<int>()];
    const json& vv = g.doc["bufferViews"][s["values"]["bufferView"].get<int>()];
    for (std::size_t e = 0; e < n; ++e) {
      std::uint32_t i;
      std::memcpy(&i, g.bin.data() + iv["byteOffset"].get<std::size_t>() + 4 * e, 4);
      std::memcpy(out.data() + width * i, g.bin.data() + vv["byteOffset"].get<std::size_t>() + 4 * width * e,
                  4 * width);
    }
  }
  return out;
}

// glTF 2.0 §3.11 "Animations" and Appendix C "Interpolation", for a `weights` channel of m targets.
std::vector<double> sample(const Glb& g, double t) {
  const json& sampler = g.doc["animations"][0]["samplers"][0];
  const std::vector<float> in = floats(g, sampler["input"]);
  const std::vector<float> out = floats(g, sampler["output"]);
  const std::string kind = sampler["interpolation"];
  const std::size_t K = in.size();
  const bool cubic = kind == "CUBICSPLINE";
  const std::size_t m = out.size() / K / (cubic ? 3 : 1);
  const auto value = [&](std::size_t k, std::size_t j) { return double(out[(cubic ? 3 * k + 1 : k) * m + j]); };
  std::vector<double> w(m);
  if (t <= in.front() || t >= in.back()) {
    const std::size_t k = t <= in.front() ? 0 : K - 1;
    for (std::size_t j = 0; j < m; ++j) w[j] = value(k, j);
    return w;
  }
  std::size_t k = 0;
  while (!(t >= in[k] && t < in[k + 1])) ++k;
  const double td = double(in[k + 1]) - in[k], s = (t - in[k]) / td;
  for (std::size_t j = 0; j < m; ++j) {
    if (kind == "STEP")
      w[j] = value(k, j);
    else if (kind == "LINEAR")
      w[j] = (1 - s) * value(k, j) + s * value(k + 1, j);
    else {
      const double b = out[(3 * k + 2) * m + j], a = out[(3 * (k + 1)) * m + j];
      w[j] = (2 * s * s * s - 3 * s * s + 1) * value(k, j) + td * (s * s * s - 2 * s * s + s) * b +
             (-2 * s * s * s + 3 * s * s) * value(k + 1, j) + td * (s * s * s - s * s) * a;
    }
  }
  return w;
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
