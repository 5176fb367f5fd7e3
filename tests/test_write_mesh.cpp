// Tests of io/write_mesh.h and io/atomic_file.h: round trips through every writer, glTF
// structure, atomic replacement.
#include "multimorph/io/write_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <unistd.h>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/read_mesh.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() / ("mm_write_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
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
  for (const Case& c : {Case{"m.obj", {}}, Case{"m.off", {}}, Case{"m.wrl", {}}, Case{"m.ply", {}},
                        Case{"a.ply", {.ascii = true}}, Case{"m.vrml", {}}, Case{"M.OBJ", {}}}) {
    SCOPED_TRACE(c.file);
    mm::write_mesh(dir / c.file, mesh, c.options);
    const mm::TriMesh back = mm::read_mesh(dir / c.file);
    EXPECT_EQ(back.positions, mesh.positions);  // bit for bit
    EXPECT_EQ(back.triangles, mesh.triangles);
  }
  EXPECT_EQ(read_bytes(dir / "a.ply").find("format ascii 1.0"), 4u);
  EXPECT_EQ(read_bytes(dir / "m.ply").find("format binary_little_endian 1.0"), 4u);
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
  const mm::Vec3 expected = (mesh.positions[t[1]] - mesh.positions[t[0]])
                                .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                                .normalized();
  EXPECT_NEAR(normal[0], expected.x(), 1e-6);
  EXPECT_NEAR(normal[2], expected.z(), 1e-6);
}

// Checks what the Khronos validator checks for a one-mesh file: sizes, alignment, min/max.
void check_gltf_json(const nlohmann::json& j, const std::string& bin, const mm::TriMesh& mesh) {
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["asset"]["generator"], "multimorph");
  ASSERT_EQ(j["buffers"].size(), 1u);
  const std::size_t byte_length = j["buffers"][0]["byteLength"];
  EXPECT_EQ(byte_length, 12 * mesh.positions.size() + 12 * mesh.triangles.size());
  ASSERT_GE(bin.size(), byte_length);
  for (const auto& view : j["bufferViews"]) {
    const std::size_t offset = view.value("byteOffset", 0), length = view["byteLength"];
    EXPECT_EQ(offset % 4, 0u);
    EXPECT_LE(offset + length, byte_length);
  }
  const auto& primitive = j["meshes"][0]["primitives"][0];
  EXPECT_EQ(primitive.value("mode", 4), 4);
  const auto& pos = j["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  const auto& idx = j["accessors"][primitive["indices"].get<int>()];
  EXPECT_EQ(pos["componentType"], 5126);
  EXPECT_EQ(pos["type"], "VEC3");
  EXPECT_EQ(pos["count"], mesh.positions.size());
  EXPECT_EQ(idx["componentType"], 5125);
  EXPECT_EQ(idx["type"], "SCALAR");
  EXPECT_EQ(idx["count"], 3 * mesh.triangles.size());
  EXPECT_EQ(j["bufferViews"][pos["bufferView"].get<int>()]["target"], 34962);
  EXPECT_EQ(j["bufferViews"][idx["bufferView"].get<int>()]["target"], 34963);
  // min/max are exactly those of the stored floats.
  const std::size_t pos_offset = j["bufferViews"][pos["bufferView"].get<int>()].value("byteOffset", 0);
  for (int k = 0; k < 3; ++k) {
    float lo = INFINITY, hi = -INFINITY;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      float x;
      std::memcpy(&x, bin.data() + pos_offset + 12 * v + 4 * k, 4);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    EXPECT_EQ(pos["min"][k].get<double>(), lo);
    EXPECT_EQ(pos["max"][k].get<double>(), hi);
  }
  EXPECT_EQ(j["scenes"][j.value("scene", 0)]["nodes"][0], 0);
  EXPECT_EQ(j["nodes"][0]["mesh"], 0);
}

TEST(WriteMesh, GlbStructureIsValid) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  mm::write_mesh(dir / "m.glb", mesh);
  const std::string b = read_bytes(dir / "m.glb");
  ASSERT_GE(b.size(), 28u);
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  EXPECT_EQ(b.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), b.size());
  const std::uint32_t json_length = u32(12);
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(u32(16), 0x4E4F534Au);  // "JSON"
  const nlohmann::json j = nlohmann::json::parse(b.substr(20, json_length));
  const std::size_t bin_header = 20 + json_length;
  ASSERT_LE(bin_header + 8, b.size());
  const std::uint32_t bin_length = u32(bin_header);
  EXPECT_EQ(u32(bin_header + 4), 0x004E4942u);  // "BIN\0"
  EXPECT_EQ(bin_length % 4, 0u);
  EXPECT_EQ(bin_header + 8 + bin_length, b.size());
  EXPECT_FALSE(j["buffers"][0].contains("uri"));
  EXPECT_LT(bin_length - j["buffers"][0]["byteLength"].get<std::size_t>(), 4u);  // padding only
  check_gltf_json(j, b.substr(bin_header + 8), mesh);
}

TEST(WriteMesh, GltfEmbedsItsBuffer) {
  TempDir dir;
  const mm::TriMesh mesh = bumpy_icosphere(1);
  mm::write_mesh(dir / "m.gltf", mesh);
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
  check_gltf_json(j, bin, mesh);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"m.gltf"});  // nothing beside it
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
  }  // destroyed without commit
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
