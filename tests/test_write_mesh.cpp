// Tests of io/write_mesh.h and io/atomic_file.h: round trips through every writer, glTF
// structure, atomic replacement.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "glb_reader.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/write_mesh.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = mm::test::scratch_root("write_test") / std::to_string(counter++);
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path operator/(const std::string& name) const { return path / name; }
  [[nodiscard]] std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void write_bytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Icosahedron subdivided `levels` times, pushed off the unit sphere by awkward amounts so that
// positions need all 17 significant digits.
mm::TriMesh bumpy_icosphere(int levels) {
  mm::TriMesh m = mm::test::icosphere(levels);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> bump(0.9, 1.1);
  for (mm::Vec3& x : m.positions) x = x.normalized() * bump(rng) * 3.0000000000000004 + mm::Vec3(1e-7, -1e5, 0.1);
  return m;
}

// Maps each vertex of `got` to the vertex of `want` at (nearly) the same place; -1 if none.
std::vector<int> match_vertices(const mm::TriMesh& want, const mm::TriMesh& got, double tolerance) {
  std::vector<int> map(got.positions.size(), -1);
  for (std::size_t i = 0; i < got.positions.size(); ++i) {
    double best = tolerance;
    for (std::size_t j = 0; j < want.positions.size(); ++j) {
      const double d = (got.positions[i] - want.positions[j]).lpNorm<Eigen::Infinity>();
      if (d <= best) {
        best = d;
        map[i] = static_cast<int>(j);
      }
    }
  }
  return map;
}

// Same triangles as sets, each up to rotation of its corners (orientation must match).
void expect_same_triangles(const mm::TriMesh& want, const mm::TriMesh& got, const std::vector<int>& map) {
  const auto canonical = [](mm::Tri t) {
    while (t[0] != std::min({t[0], t[1], t[2]})) t = {t[1], t[2], t[0]};
    return t;
  };
  std::vector<mm::Tri> a, b;
  for (const mm::Tri& t : want.triangles) a.push_back(canonical(t));
  for (const mm::Tri& t : got.triangles) b.push_back(canonical({map[t[0]], map[t[1]], map[t[2]]}));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
}

// ---------------------------------------------------------------- round trips

TEST(WriteMesh, TextAndPlyRoundTripsAreExact) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(2);
  struct Case {
    const char* file;
    mm::WriteOptions options;
  };
  for (const std::optional<double> crease : {std::optional<double>(), std::optional<double>(30.0)}) {
    for (Case c : {Case{"m.obj", {}}, Case{"m.off", {}}, Case{"m.wrl", {}}, Case{"m.ply", {}},
                   Case{"a.ply", {.ascii = true}}, Case{"m.vrml", {}}, Case{"M.OBJ", {}}}) {
      SCOPED_TRACE(std::string(c.file) + (crease ? " with normals" : ""));
      c.options.crease_angle_deg = crease;
      mm::write_mesh(dir / c.file, mesh, c.options);
      mm::ReadInfo info;
      const mm::TriMesh back = mm::read_mesh(dir / c.file, &info);
      EXPECT_EQ(back.positions, mesh.positions);  // bit for bit
      EXPECT_EQ(back.triangles, mesh.triangles);
      EXPECT_EQ(info.meshes_merged, 1);
    }
    EXPECT_EQ(read_bytes(dir / "a.ply").find("format ascii 1.0"), 4u);
    EXPECT_EQ(read_bytes(dir / "m.ply").find("format binary_little_endian 1.0"), 4u);
    EXPECT_EQ(read_bytes(dir / "m.obj").find("\nvn ") != std::string::npos, crease.has_value());
    EXPECT_EQ(read_bytes(dir / "m.off").rfind("NOFF\n", 0) == 0, crease.has_value());
    EXPECT_EQ(read_bytes(dir / "m.ply").find("property double nx\n") != std::string::npos, crease.has_value());
    EXPECT_EQ(read_bytes(dir / "m.wrl").find("normalIndex [") != std::string::npos, crease.has_value());
  }
}

TEST(WriteMesh, EncodedBytesAreTheFileBytes) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  for (const std::string format : mm::writable_formats()) {
    for (const std::optional<double> crease : {std::optional<double>(), std::optional<double>(30.0)}) {
      SCOPED_TRACE(format);
      const mm::WriteOptions options{.crease_angle_deg = crease, .name = "m"};
      mm::write_mesh(dir / ("m." + format), mesh, options);
      mm::WriteOptions encoded = options;
      encoded.format = format;
      EXPECT_EQ(mm::encode_mesh(mesh, encoded), read_bytes(dir / ("m." + format)));
    }
  }
  const std::vector<mm::TriMesh> meshes{mesh, bumpy_icosphere(2)};
  const std::vector<std::string> names{"a", "b"};
  mm::write_meshes_glb(dir / "both.glb", meshes, names);
  EXPECT_EQ(mm::encode_meshes_glb(meshes, names), read_bytes(dir / "both.glb"));
  EXPECT_THROW((void)mm::encode_mesh(mesh, {}), mm::InvalidInput);  // no format: nothing to go by
  EXPECT_THROW((void)mm::encode_mesh(mesh, {.format = "xyz"}), mm::IoError);
}

TEST(WriteMesh, FloatFormatsRoundTripWithinFloatPrecision) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(2);
  for (const char* file : {"m.stl", "m.gltf", "m.glb"}) {
    SCOPED_TRACE(file);
    mm::write_mesh(dir / file, mesh);
    const mm::TriMesh back = mm::read_mesh(dir / file);
    ASSERT_EQ(back.num_vertices(), mesh.num_vertices());
    ASSERT_EQ(back.num_faces(), mesh.num_faces());
    const std::vector<int> map = match_vertices(mesh, back, 1e5 * 1e-7);  // float32 at |x| ~ 1e5
    EXPECT_EQ(std::count(map.begin(), map.end(), -1), 0);
    std::vector<int> sorted = map;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());  // a bijection
    expect_same_triangles(mesh, back, map);
  }
}

TEST(WriteMesh, SpecialValuesSurviveTextFormats) {
  TempDir dir;
  mm::TriMesh mesh;
  mesh.positions = {{-0.0, 1e-310, 1.7976931348623157e308}, {0.1, 0.2, 0.3}, {NAN, INFINITY, -INFINITY}};
  mesh.triangles = {{0, 1, 2}};
  for (const char* file : {"m.obj", "m.off", "m.wrl", "m.ply"}) {
    SCOPED_TRACE(file);
    mm::write_mesh(dir / file, mesh);
    const mm::TriMesh back = mm::read_mesh(dir / file);
    ASSERT_EQ(back.num_vertices(), 3);
    EXPECT_TRUE(std::signbit(back.positions[0].x()));
    EXPECT_EQ(back.positions[0].y(), 1e-310);
    EXPECT_EQ(back.positions[0].z(), 1.7976931348623157e308);
    EXPECT_EQ(back.positions[1], mesh.positions[1]);
    EXPECT_TRUE(std::isnan(back.positions[2].x()));
    EXPECT_EQ(back.positions[2].y(), INFINITY);
    EXPECT_EQ(back.positions[2].z(), -INFINITY);
  }
}

// ---------------------------------------------------------------- format details

TEST(WriteMesh, BinaryStlLayout) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  mm::write_mesh(dir / "m.stl", mesh);
  const std::string bytes = read_bytes(dir / "m.stl");
  EXPECT_EQ(bytes.size(), 84u + 50u * mesh.triangles.size());
  EXPECT_NE(bytes.substr(0, 5), "solid");  // or readers might take it for ascii
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  EXPECT_EQ(n, mesh.triangles.size());
  float normal[3];
  std::memcpy(normal, bytes.data() + 84, 12);
  const mm::Tri& t = mesh.triangles[0];
  const mm::Vec3 expected =
      (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]).normalized();
  EXPECT_NEAR(normal[0], expected.x(), 1e-6);
  EXPECT_NEAR(normal[2], expected.z(), 1e-6);
}

// The float VEC3 attribute `name` of the first primitive, from the buffer `bin`.
std::vector<mm::Vec3> gltf_vec3s(const nlohmann::json& j, const std::string& bin, const std::string& name) {
  const auto& accessor = j["accessors"][j["meshes"][0]["primitives"][0]["attributes"][name].get<int>()];
  const auto& view = j["bufferViews"][accessor["bufferView"].get<int>()];
  const std::size_t offset = view.value("byteOffset", 0) + accessor.value("byteOffset", 0);
  std::vector<mm::Vec3> out(accessor["count"].get<std::size_t>());
  if (offset + 12 * out.size() > bin.size()) {
    ADD_FAILURE() << name << " runs past the buffer";
    return {};
  }
  for (std::size_t v = 0; v < out.size(); ++v) {
    float x[3];
    std::memcpy(x, bin.data() + offset + 12 * v, 12);
    out[v] = {x[0], x[1], x[2]};
  }
  return out;
}

// Checks what the Khronos validator checks for a one-mesh file: sizes, alignment, min/max,
// unit normals. `nv` vertices (after any split by normal), `nf` triangles.
void check_gltf_json(const nlohmann::json& j, const std::string& bin, std::size_t nv, std::size_t nf) {
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["asset"]["generator"], "multimorph");
  ASSERT_EQ(j["buffers"].size(), 1u);
  const auto& primitive = j["meshes"][0]["primitives"][0];
  const bool has_normals = primitive["attributes"].contains("NORMAL");
  const std::size_t byte_length = j["buffers"][0]["byteLength"];
  EXPECT_EQ(byte_length, 12 * nv * (has_normals ? 2 : 1) + 12 * nf);
  ASSERT_GE(bin.size(), byte_length);
  for (const auto& view : j["bufferViews"]) {
    const std::size_t offset = view.value("byteOffset", 0), length = view["byteLength"];
    EXPECT_EQ(offset % 4, 0u);
    EXPECT_LE(offset + length, byte_length);
  }
  EXPECT_EQ(primitive.value("mode", 4), 4);
  const auto& pos = j["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  const auto& idx = j["accessors"][primitive["indices"].get<int>()];
  EXPECT_EQ(pos["componentType"], 5126);
  EXPECT_EQ(pos["type"], "VEC3");
  EXPECT_EQ(pos["count"], nv);
  EXPECT_EQ(idx["componentType"], 5125);
  EXPECT_EQ(idx["type"], "SCALAR");
  EXPECT_EQ(idx["count"], 3 * nf);
  EXPECT_EQ(j["bufferViews"][pos["bufferView"].get<int>()]["target"], 34962);
  EXPECT_EQ(j["bufferViews"][idx["bufferView"].get<int>()]["target"], 34963);
  // min/max are exactly those of the stored floats.
  const std::vector<mm::Vec3> xyz = gltf_vec3s(j, bin, "POSITION");
  for (int k = 0; k < 3; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (const mm::Vec3& x : xyz) {
      lo = std::min(lo, x[k]);
      hi = std::max(hi, x[k]);
    }
    EXPECT_EQ(pos["min"][k].get<double>(), lo);
    EXPECT_EQ(pos["max"][k].get<double>(), hi);
  }
  if (has_normals) {
    const auto& normal = j["accessors"][primitive["attributes"]["NORMAL"].get<int>()];
    EXPECT_EQ(normal["componentType"], 5126);
    EXPECT_EQ(normal["type"], "VEC3");
    EXPECT_EQ(normal["count"], nv);
    EXPECT_EQ(j["bufferViews"][normal["bufferView"].get<int>()]["target"], 34962);
    for (const mm::Vec3& n : gltf_vec3s(j, bin, "NORMAL")) EXPECT_NEAR(n.norm(), 1.0, 1e-6);
  }
  EXPECT_EQ(j["scenes"][j.value("scene", 0)]["nodes"][0], 0);
  EXPECT_EQ(j["nodes"][0]["mesh"], 0);
}

using mm::test::Glb;
using mm::test::read_glb;  // the container structure checked

TEST(WriteMesh, GlbStructureIsValid) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  mm::write_mesh(dir / "m.glb", mesh);
  const Glb glb = read_glb(dir / "m.glb");
  EXPECT_FALSE(glb.doc["meshes"][0]["primitives"][0]["attributes"].contains("NORMAL"));
  check_gltf_json(glb.doc, glb.bin, mesh.positions.size(), mesh.triangles.size());
}

TEST(WriteMesh, GltfEmbedsItsBuffer) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  // 180 degrees: no edge is a crease, so no vertex is split.
  for (const std::optional<double> crease : {std::optional<double>(), std::optional<double>(180.0)}) {
    mm::write_mesh(dir / "m.gltf", mesh, {.crease_angle_deg = crease});
    const nlohmann::json j = nlohmann::json::parse(read_bytes(dir / "m.gltf"));
    const std::string uri = j["buffers"][0]["uri"];
    const std::string prefix = "data:application/octet-stream;base64,";
    ASSERT_EQ(uri.rfind(prefix, 0), 0u);
    // Decode the base64 payload.
    std::string bin;
    unsigned bits = 0;
    int count = 0;
    for (const char c : uri.substr(prefix.size())) {
      const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      const char* at = std::strchr(table, c);
      if (c == '=' || at == nullptr) break;
      bits = (bits << 6) | static_cast<unsigned>(at - table);
      if ((count += 6) >= 8) {
        count -= 8;
        bin.push_back(static_cast<char>((bits >> count) & 0xFF));
      }
    }
    EXPECT_EQ(j["meshes"][0]["primitives"][0]["attributes"].contains("NORMAL"), crease.has_value());
    check_gltf_json(j, bin, mesh.positions.size(), mesh.triangles.size());
    EXPECT_EQ(dir.files(), std::vector<std::string>{"m.gltf"});  // nothing beside it
  }
}

// Several meshes in one .glb (view's originals.glb): one mesh and one named node per input, in
// order, each with its own vertices, triangles and coordinates.
TEST(WriteMesh, MeshesGlbHoldsOneNamedNodePerMesh) {
  TempDir dir;
  const std::vector<mm::TriMesh> meshes = {bumpy_icosphere(1), mm::test::cube()};
  const std::vector<std::string> names = {"ball", "box"};
  mm::write_meshes_glb(dir / "both.glb", meshes, names);
  const Glb glb = read_glb(dir / "both.glb");
  const nlohmann::json& j = glb.doc;
  ASSERT_EQ(j["nodes"].size(), 2u);
  ASSERT_EQ(j["meshes"].size(), 2u);
  EXPECT_EQ(j["scenes"][j.value("scene", 0)]["nodes"], nlohmann::json::array({0, 1}));
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const nlohmann::json& node = j["nodes"][i];
    EXPECT_EQ(node["name"], names[i]);
    const nlohmann::json& mesh = j["meshes"][node["mesh"].get<int>()];
    EXPECT_EQ(mesh["name"], names[i]);
    const nlohmann::json& primitive = mesh["primitives"][0];
    EXPECT_FALSE(primitive["attributes"].contains("NORMAL"));
    const auto element = [&](int accessor_index, std::size_t k, std::size_t bytes) {
      const nlohmann::json& a = j["accessors"][accessor_index];
      const nlohmann::json& view = j["bufferViews"][a["bufferView"].get<int>()];
      EXPECT_EQ(view.value("byteOffset", 0u) % 4, 0u);
      return glb.bin.data() + view.value("byteOffset", 0u) + a.value("byteOffset", 0u) + k * bytes;
    };
    const int pos = primitive["attributes"]["POSITION"], idx = primitive["indices"];
    ASSERT_EQ(j["accessors"][pos]["count"], meshes[i].positions.size());
    ASSERT_EQ(j["accessors"][idx]["count"], 3 * meshes[i].triangles.size());
    for (std::size_t v = 0; v < meshes[i].positions.size(); ++v) {
      float x[3];
      std::memcpy(x, element(pos, v, 12), 12);
      for (int k = 0; k < 3; ++k) ASSERT_EQ(x[k], static_cast<float>(meshes[i].positions[v][k]));
    }
    for (std::size_t c = 0; c < 3 * meshes[i].triangles.size(); ++c) {
      std::uint32_t corner;
      std::memcpy(&corner, element(idx, c, 4), 4);
      ASSERT_EQ(corner, static_cast<std::uint32_t>(meshes[i].triangles[c / 3][c % 3]));
    }
  }
  EXPECT_THROW(mm::write_meshes_glb(dir / "x.glb", meshes, std::vector<std::string>{"one"}), mm::InvalidInput);
  EXPECT_THROW(mm::write_meshes_glb(dir / "x.glb", std::vector<mm::TriMesh>{meshes[0], {}}, names), mm::IoError);
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

// ---------------------------------------------------------------- normals

// An OBJ's `vn` vectors and, per corner 3f+k, the 0-based normal index of its `f a//n` token.
struct ObjNormals {
  std::vector<mm::Vec3> normals;
  std::vector<int> corner;
};
ObjNormals obj_normals(const fs::path& path) {
  ObjNormals out;
  std::istringstream in(read_bytes(path));
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "vn") {
      mm::Vec3 n;
      words >> n.x() >> n.y() >> n.z();
      out.normals.push_back(n);
    } else if (key == "f") {
      for (std::string corner; words >> corner;) {
        const std::size_t slashes = corner.find("//");
        out.corner.push_back(slashes == std::string::npos ? -1 : std::stoi(corner.substr(slashes + 2)) - 1);
      }
    }
  }
  return out;
}

TEST(WriteNormals, ObjCubeCornersGetTheirFaceNormal) {
  TempDir dir;
  const mm::TriMesh cube = mm::test::cube();
  mm::write_mesh(dir / "c.obj", cube, {.crease_angle_deg = 30.0});
  const ObjNormals obj = obj_normals(dir / "c.obj");
  EXPECT_EQ(obj.normals.size(), 6u);  // one per side
  ASSERT_EQ(obj.corner.size(), 3 * cube.triangles.size());
  const std::vector<mm::Vec3> fn = mm::face_normals(cube);
  for (std::size_t c = 0; c < obj.corner.size(); ++c) {
    ASSERT_GE(obj.corner[c], 0);
    ASSERT_LT(obj.corner[c], static_cast<int>(obj.normals.size()));
    EXPECT_EQ(obj.normals[obj.corner[c]], fn[c / 3]) << "corner " << c;
  }
  const mm::TriMesh back = mm::read_mesh(dir / "c.obj");
  EXPECT_EQ(back.positions, cube.positions);
  EXPECT_EQ(back.triangles, cube.triangles);
}

TEST(WriteNormals, ObjSphereHasOneNormalPerVertex) {
  TempDir dir;
  const mm::TriMesh sphere = mm::test::icosphere(3);
  mm::write_mesh(dir / "s.obj", sphere, {.crease_angle_deg = 30.0});
  const ObjNormals obj = obj_normals(dir / "s.obj");
  EXPECT_EQ(obj.normals.size(), sphere.positions.size());
  ASSERT_EQ(obj.corner.size(), 3 * sphere.triangles.size());
  std::vector<int> normal_of(sphere.positions.size(), -1);  // every corner of a vertex: one normal
  for (std::size_t c = 0; c < obj.corner.size(); ++c) {
    int& n = normal_of[sphere.triangles[c / 3][c % 3]];
    if (n == -1) n = obj.corner[c];
    EXPECT_EQ(obj.corner[c], n);
  }
  for (std::size_t v = 0; v < sphere.positions.size(); ++v)
    EXPECT_LT((obj.normals[normal_of[v]] - sphere.positions[v]).norm(), 0.01);  // radial
}

TEST(WriteNormals, GltfSplitsVerticesOnlyAtCreases) {
  TempDir dir;
  struct Case {
    mm::TriMesh mesh;
    std::size_t vertices;  // in the file
  };
  const mm::TriMesh sphere = mm::test::icosphere(3);
  for (const Case& c : {Case{mm::test::cube(), 24}, Case{sphere, sphere.positions.size()}}) {
    SCOPED_TRACE(c.vertices);
    mm::write_mesh(dir / "m.glb", c.mesh, {.crease_angle_deg = 30.0});
    const Glb glb = read_glb(dir / "m.glb");
    check_gltf_json(glb.doc, glb.bin, c.vertices, c.mesh.triangles.size());
    const std::vector<mm::Vec3> xyz = gltf_vec3s(glb.doc, glb.bin, "POSITION");
    const std::vector<mm::Vec3> normals = gltf_vec3s(glb.doc, glb.bin, "NORMAL");
    ASSERT_EQ(xyz.size(), c.vertices);
    ASSERT_EQ(normals.size(), c.vertices);
    // The original vertices keep their numbers; the copies come after them.
    for (std::size_t v = 0; v < c.mesh.positions.size(); ++v)
      EXPECT_EQ(xyz[v], c.mesh.positions[v].cast<float>().cast<double>());
    // Each vertex's normal is that of the corners using it.
    const std::vector<mm::Vec3> corner = mm::corner_normals(c.mesh, 30.0);
    const auto& primitive = glb.doc["meshes"][0]["primitives"][0];
    const auto& indices_view =
        glb.doc["bufferViews"][glb.doc["accessors"][primitive["indices"].get<int>()]["bufferView"].get<int>()];
    const std::size_t offset = indices_view.value("byteOffset", 0);
    ASSERT_LE(offset + 4 * corner.size(), glb.bin.size());
    for (std::size_t k = 0; k < corner.size(); ++k) {
      std::uint32_t v;
      std::memcpy(&v, glb.bin.data() + offset + 4 * k, 4);
      ASSERT_LT(v, c.vertices);
      EXPECT_LT((normals[v] - corner[k]).norm(), 1e-6) << "corner " << k;
    }
    // Read back (Assimp welds the copies): the same surface.
    const mm::TriMesh back = mm::read_mesh(dir / "m.glb");
    ASSERT_EQ(back.num_faces(), c.mesh.num_faces());
    const std::vector<int> map = match_vertices(c.mesh, back, 1e-6);
    EXPECT_EQ(std::count(map.begin(), map.end(), -1), 0);
    expect_same_triangles(c.mesh, back, map);
  }
}

// Columns 4 to 6 of the `count` vertex lines of an ascii PLY or an OFF written by write_mesh.
std::vector<mm::Vec3> normal_columns(const fs::path& path, std::size_t count) {
  std::istringstream in(read_bytes(path));
  const bool ply = path.extension() == ".ply";
  int header_lines = ply ? 0 : 3;  // NOFF, comment, counts
  for (std::string line; (ply || header_lines-- > 0) && std::getline(in, line);)
    if (ply && line == "end_header") break;
  std::vector<mm::Vec3> normals(count);
  for (mm::Vec3& n : normals) {
    mm::Vec3 x;
    in >> x.x() >> x.y() >> x.z() >> n.x() >> n.y() >> n.z();
  }
  EXPECT_TRUE(in) << path;
  return normals;
}

TEST(WriteNormals, PlyAndOffHoldVertexNormals) {
  TempDir dir;
  const mm::TriMesh cube = mm::test::cube();
  const std::vector<mm::Vec3> expected = mm::vertex_normals(cube);  // crease angle unused
  for (const char* file : {"c.ply", "c.off"}) {
    SCOPED_TRACE(file);
    mm::write_mesh(dir / file, cube, {.ascii = true, .crease_angle_deg = 30.0});
    EXPECT_EQ(normal_columns(dir / file, cube.positions.size()), expected);
    const mm::TriMesh back = mm::read_mesh(dir / file);
    EXPECT_EQ(back.positions, cube.positions);
    EXPECT_EQ(back.triangles, cube.triangles);
  }
  EXPECT_NE(read_bytes(dir / "c.ply").find("property double nx\nproperty double ny\nproperty double nz\n"),
            std::string::npos);
}

TEST(WriteNormals, DegenerateFacesAndUnusedVerticesGetUnitNormals) {
  TempDir dir;
  // An octahedron with its edge 0-2 split at a vertex 6 that then collapses onto vertex 0 (two
  // faces of zero area, as a blend can make), an unused vertex 7 and a face 8-8-8.
  mm::TriMesh mesh = mm::test::octahedron();
  mesh.triangles[0] = {0, 6, 4};
  mesh.triangles[4] = {6, 0, 5};
  mesh.triangles.push_back({6, 2, 4});
  mesh.triangles.push_back({2, 6, 5});
  mesh.triangles.push_back({8, 8, 8});
  mesh.positions.push_back(mesh.positions[0]);
  mesh.positions.push_back({7.0, 7.0, 7.0});
  mesh.positions.push_back({9.0, 9.0, 9.0});
  const std::size_t nv = mesh.positions.size();
  for (const char* file : {"d.obj", "d.off", "d.ply", "d.wrl"}) {
    SCOPED_TRACE(file);
    mm::write_mesh(dir / file, mesh, {.ascii = true, .crease_angle_deg = 30.0});
    EXPECT_EQ(read_bytes(dir / file).find("nan"), std::string::npos);
    EXPECT_EQ(mm::read_mesh(dir / file).triangles, mesh.triangles);
  }
  const ObjNormals obj = obj_normals(dir / "d.obj");
  for (const mm::Vec3& n : obj.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_EQ(std::count(obj.corner.begin(), obj.corner.end(), -1), 0);
  for (const char* file : {"d.off", "d.ply"})
    for (const mm::Vec3& n : normal_columns(dir / file, nv)) EXPECT_NEAR(n.norm(), 1.0, 1e-12) << file;
  mm::write_mesh(dir / "d.glb", mesh, {.crease_angle_deg = 30.0});
  const Glb glb = read_glb(dir / "d.glb");
  const std::vector<mm::Vec3> normals = gltf_vec3s(glb.doc, glb.bin, "NORMAL");
  EXPECT_EQ(normals.size(), gltf_vec3s(glb.doc, glb.bin, "POSITION").size());
  for (const mm::Vec3& n : normals) EXPECT_NEAR(n.norm(), 1.0, 1e-6);
}

TEST(WriteNormals, CreaseAngleOutOfRangeIsTheCallersMistake) {
  TempDir dir;
  for (const double bad : {-1.0, 181.0, double(NAN)})
    EXPECT_THROW(mm::write_mesh(dir / "m.obj", mm::test::cube(), {.crease_angle_deg = bad}), mm::InvalidInput);
  EXPECT_TRUE(dir.files().empty());
}

TEST(WriteMesh, GltfRejectsWhatItCannotHold) {
  TempDir dir;
  EXPECT_THROW(mm::write_mesh(dir / "e.glb", mm::TriMesh{}), mm::IoError);
  mm::TriMesh mesh = bumpy_icosphere(0);
  mesh.positions[3].x() = 1e39;  // not a float
  EXPECT_THROW(mm::write_mesh(dir / "big.gltf", mesh), mm::IoError);
  EXPECT_TRUE(dir.files().empty());
}

// ---------------------------------------------------------------- errors and atomicity

TEST(WriteMesh, UnknownFormatNamesItAndListsTheKnownOnes) {
  TempDir dir;
  try {
    mm::write_mesh(dir / "m.xyz", bumpy_icosphere(0));
    FAIL();
  } catch (const mm::IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'xyz'"), std::string::npos) << what;
    EXPECT_NE(what.find("obj"), std::string::npos) << what;
    EXPECT_NE(what.find("glb"), std::string::npos) << what;
  }
  EXPECT_THROW(mm::write_mesh(dir / "noext", bumpy_icosphere(0)), mm::IoError);
  EXPECT_NO_THROW(mm::write_mesh(dir / "noext", bumpy_icosphere(0), {.format = "off"}));
  const std::vector<std::string> formats = mm::writable_formats();
  EXPECT_TRUE(std::is_sorted(formats.begin(), formats.end()));
}

TEST(WriteMesh, BadIndicesAreTheCallersMistake) {
  TempDir dir;
  mm::TriMesh mesh = bumpy_icosphere(0);
  mesh.triangles[4][1] = 12;
  EXPECT_THROW(mm::write_mesh(dir / "m.obj", mesh), mm::InvalidInput);
  mesh.triangles[4][1] = -1;
  EXPECT_THROW(mm::write_mesh(dir / "m.ply", mesh), mm::InvalidInput);
  EXPECT_TRUE(dir.files().empty());
}

TEST(AtomicWrite, ReplacesOnlyOnCommit) {
  TempDir dir;
  write_bytes(dir / "t.txt", "old");
  {
    mm::AtomicFile file(dir / "t.txt");
    file.write("new contents");
    EXPECT_EQ(file.temporary().parent_path(), dir.path);
    EXPECT_TRUE(fs::exists(file.temporary()));
    EXPECT_EQ(read_bytes(dir / "t.txt"), "old");  // not yet
  }                                               // destroyed without commit
  EXPECT_EQ(read_bytes(dir / "t.txt"), "old");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"t.txt"});

  mm::write_file_atomically(dir / "t.txt", "new");
  EXPECT_EQ(read_bytes(dir / "t.txt"), "new");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"t.txt"});
}

TEST(AtomicWrite, ExceptionMidWriteLeavesNoTrace) {
  TempDir dir;
  write_bytes(dir / "m.obj", "precious");
  try {
    mm::AtomicFile file(dir / "m.obj");
    file.write(std::string(3 << 20, 'x'));  // more than the buffer: really on disk
    throw std::runtime_error("writer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_bytes(dir / "m.obj"), "precious");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"m.obj"});
}

TEST(AtomicWrite, FailedWritesDoNotClobberTheTarget) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  // A glTF that cannot be written: the old file stays.
  write_bytes(dir / "m.gltf", "precious");
  mm::TriMesh bad = mesh;
  bad.positions[0].x() = NAN;
  EXPECT_THROW(mm::write_mesh(dir / "m.gltf", bad), mm::IoError);
  EXPECT_EQ(read_bytes(dir / "m.gltf"), "precious");
  // Unwritable directory (a regular file in the way; chmod would not stop root).
  write_bytes(dir / "file", "x");
  EXPECT_THROW(mm::write_mesh(dir / "file" / "m.obj", mesh), mm::IoError);
  EXPECT_THROW(mm::write_mesh(dir / "missing" / "m.obj", mesh), mm::IoError);
  // The rename fails: the target is a non-empty directory.
  fs::create_directories(dir / "d.ply" / "inside");
  try {
    mm::write_mesh(dir / "d.ply", mesh);
    FAIL();
  } catch (const mm::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("d.ply"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(dir / "d.ply" / "inside"));
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"d.ply", "file", "m.gltf"}));
}

TEST(AtomicWrite, KeepsThePermissionsOfTheFileItReplaces) {
  TempDir dir;
  write_bytes(dir / "m.off", "old");
  fs::permissions(dir / "m.off", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  mm::write_mesh(dir / "m.off", bumpy_icosphere(0));
  EXPECT_EQ(fs::status(dir / "m.off").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(AtomicWrite, FollowsSymlinks) {
  TempDir dir;
  write_bytes(dir / "real.obj", "old");
  fs::create_symlink(dir / "real.obj", dir / "link.obj");
  mm::write_mesh(dir / "link.obj", bumpy_icosphere(0));
  EXPECT_TRUE(fs::is_symlink(dir / "link.obj"));
  EXPECT_EQ(mm::read_mesh(dir / "real.obj").num_faces(), 20);
}

}  // namespace
