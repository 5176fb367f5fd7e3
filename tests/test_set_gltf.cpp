// The compatible set as glTF 2.0 morph targets (io/set_gltf.h), checked against the file's own
// bytes the way a glTF viewer reads them.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "glb_reader.h"
#include "multimorph/blend/blend.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace mm {
namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = mm::test::scratch_root("set_gltf");
  fs::create_directories(d);
  return d / name;
}

CompatibleSet make_set() {
  const TriMesh base = test::grid_torus(30, 20);
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<TriMesh> meshes(4, base);
  for (Vec3& p : meshes[1].positions) p += Vec3(g(rng), g(rng), g(rng));
  for (int v = 0; v < 12; ++v) meshes[2].positions[v] += Vec3(g(rng), g(rng), g(rng));  // local: sparse
  for (Vec3& p : meshes[3].positions) p = 2.0 * p + Vec3(1, 2, 3);
  return make_compatible_set(meshes, {"ring", "noisy", "bump", "big"});
}

// What a glTF viewer does: parse the GLB (glb_reader.h), read accessors (dense or sparse) as float32.
using test::Glb;

std::vector<float> read_accessor(const Glb& g, int index) {
  const auto& a = g.doc["accessors"][index];
  EXPECT_EQ(a["componentType"], 5126);
  EXPECT_EQ(a["type"], "VEC3");
  const size_t count = a["count"];
  std::vector<float> out(3 * count, 0.0f);
  auto view_at = [&](const nlohmann::json& view_index, size_t extra) {
    const auto& v = g.doc["bufferViews"][view_index.get<int>()];
    return g.bin.data() + v.value("byteOffset", 0) + extra;
  };
  if (a.contains("bufferView"))
    std::memcpy(out.data(), view_at(a["bufferView"], a.value("byteOffset", 0)), out.size() * 4);
  if (a.contains("sparse")) {
    const auto& s = a["sparse"];
    const size_t k = s["count"];
    EXPECT_EQ(s["indices"]["componentType"], 5125);
    std::vector<std::uint32_t> idx(k);
    std::memcpy(idx.data(), view_at(s["indices"]["bufferView"], s["indices"].value("byteOffset", 0)), 4 * k);
    const char* values = view_at(s["values"]["bufferView"], s["values"].value("byteOffset", 0));
    for (size_t e = 0; e < k; ++e) std::memcpy(&out[3 * idx[e]], values + 12 * e, 12);
  }
  // glTF requires min/max on POSITION accessors (targets too), equal to the data.
  EXPECT_TRUE(a.contains("min") && a.contains("max"));
  for (int c = 0; c < 3; ++c) {
    float lo = INFINITY, hi = -INFINITY;
    for (size_t v = 0; v < count; ++v) {
      lo = std::min(lo, out[3 * v + c]);
      hi = std::max(hi, out[3 * v + c]);
    }
    EXPECT_EQ(a["min"][c].get<double>(), lo);
    EXPECT_EQ(a["max"][c].get<double>(), hi);
  }
  return out;
}

TEST(SetGlb, RoundTripKeepsNamesConnectivityAndFloatPositions) {
  const CompatibleSet set = make_set();
  for (bool sparse : {true, false}) {
    const fs::path path = scratch(sparse ? "sparse.glb" : "dense.glb");
    write_set_glb(path, set, {.sparse_targets = sparse});
    const CompatibleSet back = read_set_glb(path);
    EXPECT_EQ(back.names, set.names);
    EXPECT_EQ(back.triangles, set.triangles);
    ASSERT_EQ(back.num_objects(), set.num_objects());
    for (int i = 0; i < set.num_objects(); ++i)
      for (int v = 0; v < set.num_vertices(); ++v)
        EXPECT_LE((back.shapes[i][v] - set.shapes[i][v]).norm(), 1e-6 * (1 + set.shapes[i][v].norm()));
    // the local target is exactly the base away from its moved vertices
    for (int v = 12; v < set.num_vertices(); ++v) EXPECT_EQ(back.shapes[2][v], back.shapes[0][v]);
  }
  EXPECT_LT(fs::file_size(scratch("sparse.glb")), fs::file_size(scratch("dense.glb")));
}

TEST(SetGlb, EncodedBytesAreTheFileBytesAndDecodeAsTheFile) {
  const CompatibleSet set = make_set();
  const fs::path path = scratch("encoded.glb");
  write_set_glb(path, set);
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bytes = encode_set_glb(set);
  EXPECT_EQ(bytes, file);
  const CompatibleSet from_file = read_set_glb(path), from_bytes = decode_set_glb(bytes, "memory");
  EXPECT_EQ(from_bytes.names, from_file.names);
  EXPECT_EQ(from_bytes.triangles, from_file.triangles);
  EXPECT_EQ(from_bytes.shapes, from_file.shapes);
  try {
    (void)decode_set_glb(bytes.substr(0, 100), "memory");
    ADD_FAILURE() << "a cut set decoded";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("memory: ", 0), 0u) << e.what();
  }
}

TEST(SetGlb, RelativeBlendEqualsWhatAViewerComputes) {
  const CompatibleSet set = make_set();
  const fs::path path = scratch("viewer.glb");
  write_set_glb(path, set);
  const Glb g = test::read_glb(path);
  EXPECT_EQ(g.doc["asset"]["version"], "2.0");
  const auto& mesh = g.doc["meshes"][0];
  EXPECT_EQ(mesh["extras"]["targetNames"], nlohmann::json({"noisy", "bump", "big"}));
  EXPECT_EQ(g.doc["nodes"][0]["name"], "ring");
  EXPECT_EQ(mesh["weights"].size(), 3u);
  const auto& prim = mesh["primitives"][0];
  ASSERT_EQ(prim["targets"].size(), 3u);
  EXPECT_TRUE(g.doc["accessors"][prim["targets"][1]["POSITION"].get<int>()].contains("sparse"));
  EXPECT_FALSE(g.doc["accessors"][prim["targets"][0]["POSITION"].get<int>()].contains("sparse"));

  const std::vector<float> base = read_accessor(g, prim["attributes"]["POSITION"]);
  std::vector<std::vector<float>> deltas;
  for (const auto& t : prim["targets"]) deltas.push_back(read_accessor(g, t["POSITION"]));
  const std::vector<double> w = {0.0, 0.3, 1.0, -0.25};
  const auto ours = blend_positions(set, w);
  const double tol = 1e-6 * bounding_box(set.mesh(3)).diagonal();
  for (int v = 0; v < set.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c) {
      float viewer = base[3 * v + c];  // base + Σ w·delta, in float as a GPU does
      for (int t = 0; t < 3; ++t) viewer += static_cast<float>(w[t + 1]) * deltas[t][3 * v + c];
      ASSERT_NEAR(viewer, ours[v][c], tol) << "vertex " << v;
    }
}

TEST(SetGlb, TargetEqualToTheBaseAndASingleObject) {
  const TriMesh base = test::octahedron();
  const CompatibleSet set = make_compatible_set({base, base}, {"a", "same"});
  const fs::path path = scratch("same.glb");
  write_set_glb(path, set);
  const CompatibleSet back = read_set_glb(path);
  ASSERT_EQ(back.num_objects(), 2);
  EXPECT_EQ(back.shapes[1], back.shapes[0]);
  const CompatibleSet one = make_compatible_set({base}, {"solo"});
  write_set_glb(scratch("one.glb"), one);
  EXPECT_EQ(read_set_glb(scratch("one.glb")).names, std::vector<std::string>{"solo"});
}

TEST(SetGlb, AStaticGlbReadsAsASetOfOne) {
  const fs::path path = scratch("static.glb");
  write_mesh(path, test::cube());
  const CompatibleSet s = read_set_glb(path);
  EXPECT_EQ(s.num_objects(), 1);
  EXPECT_EQ(s.num_vertices(), 8);
  EXPECT_EQ(s.triangles, test::cube().triangles);
}

TEST(SetGlb, BadFilesGiveIoErrorsNamingTheFile) {
  auto expect_io_error = [](const fs::path& p) {
    try {
      (void)read_set_glb(p);
      ADD_FAILURE() << "read " << p;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  };
  expect_io_error("/nonexistent/set.glb");
  const fs::path text = scratch("text.glb");
  std::ofstream(text) << "hello";
  expect_io_error(text);
  const fs::path empty = scratch("empty.glb");
  std::ofstream(empty).close();
  expect_io_error(empty);
  // truncated
  const fs::path good = scratch("good.glb");
  write_set_glb(good, make_set());
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path cut = scratch("cut.glb");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_io_error(cut);
  // JSON that is glTF but not a set (no meshes)
  const fs::path nomesh = scratch("nomesh.gltf");
  std::ofstream(nomesh) << R"({"asset":{"version":"2.0"}})";
  expect_io_error(nomesh);
}

// Corrupted bytes: an IoError or a readable set, never a crash or another exception.
TEST(SetGlb, CorruptedFilesNeverCrash) {
  const fs::path good = scratch("fuzz_src.glb");
  write_set_glb(good, make_set());
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937 rng(4);
  const fs::path bad = scratch("fuzz.glb");
  for (int k = 0; k < 300; ++k) {
    std::string b = bytes;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) {
      // mostly the header and JSON, where counts and offsets live
      const size_t at = rng() % 2 ? rng() % std::min<size_t>(b.size(), 2000) : rng() % b.size();
      b[at] = static_cast<char>(rng());
    }
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << b;
    try {
      const CompatibleSet s = read_set_glb(bad);
      EXPECT_EQ(s.shapes.size(), s.names.size());
    } catch (const IoError&) {
    }
  }
}

// Assimp pulls in Debian's libdraco, which exports an older copy of tinygltf: if it came first in
// the lookup order it would serve our tinygltf calls and corrupt memory (fuzz_parse_set_glb found
// it, on the file below, in a binary linked draco-first). Our tinygltf calls resolve to
// libtinygltf, and the file is a clean error.
TEST(SetGlb, TinygltfIsLibtinygltfsNotDracosCopy) {
  void* load = ::dlsym(RTLD_DEFAULT,
                       "_ZN8tinygltf8TinyGLTF19LoadASCIIFromStringEPNS_5ModelEPNSt7__cxx1112basic_stringIcSt11char_"
                       "traitsIcESaIcEEES9_PKcjRKS8_j");
  ASSERT_NE(load, nullptr);
  Dl_info info{};
  ASSERT_NE(::dladdr(load, &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("libtinygltf"), std::string::npos) << info.dli_fname;
  try {
    (void)read_set_glb(fs::path(MM_TEST_DATA_DIR) / "fuzz/set_glb-tinygltf-from-draco.gltf");
    ADD_FAILURE() << "a file of 8 meshes read as a set";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("expected one mesh (a compatible set), found 8"), std::string::npos)
        << e.what();
  }
}

// A .glb whose embedded image is malformed (fuzz_parse_set_glb found it): tinygltf's image decoder
// (stb_image) read past its buffer. A set's images are never decoded, so its mesh reads as a set of
// one (a cube's 24 corners), under the sanitizers too.
TEST(SetGlb, AMalformedEmbeddedImageIsNotDecoded) {
  const CompatibleSet s = read_set_glb(fs::path(MM_TEST_DATA_DIR) / "fuzz/set_glb-malformed-image.glb");
  EXPECT_EQ(s.num_objects(), 1);
  EXPECT_EQ(s.num_vertices(), 24);
}

TEST(SetGlb, WriteRejectsBadSetsAndIsAtomic) {
  EXPECT_THROW(write_set_glb(scratch("x.glb"), CompatibleSet{}), InvalidInput);
  CompatibleSet set = make_set();
  const fs::path path = scratch("atomic.glb");
  write_set_glb(path, set);
  const auto size = fs::file_size(path);
  set.shapes[1][0] = Vec3(1e300, 0, 0);  // not finite in float32
  EXPECT_THROW(write_set_glb(path, set), IoError);
  EXPECT_EQ(fs::file_size(path), size);  // the old file is intact
  EXPECT_THROW(write_set_glb("/nonexistent/dir/set.glb", make_set()), IoError);
}

}  // namespace
}  // namespace mm
