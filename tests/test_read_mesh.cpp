// Tests of io/read_mesh.h: the native readers, the Assimp path in its child process, and the
// errors bad files give.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <thread>

#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/write_mesh.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace {

const fs::path kModels = MM_ASSIMP_MODELS_DIR;
const fs::path kFuzz = fs::path(MM_TEST_DATA_DIR) / "fuzz";  // fuzzer findings (issue 17)

// A fresh directory, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = mm::test::scratch_root("read_test") / std::to_string(counter++);
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path operator/(const std::string& name) const { return path / name; }
};

void write_bytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

mm::TriMesh from_text(std::string_view text, std::string_view format, mm::ReadInfo* info = nullptr) {
  return mm::read_mesh_from_memory(std::as_bytes(std::span(text.data(), text.size())), format, "test", info);
}

// The IoError message of reading `text` as `format` ("" when it does not throw).
std::string error_of(std::string_view text, std::string_view format) {
  try {
    (void)from_text(text, format);
  } catch (const mm::IoError& e) {
    return e.what();
  }
  return "";
}

using mm::test::icosphere;

double polygon_area_z(const mm::TriMesh& m) {  // signed area of the projection on z = 0
  double a = 0;
  for (const mm::Tri& t : m.triangles) {
    const mm::Vec3 e1 = m.positions[t[1]] - m.positions[t[0]], e2 = m.positions[t[2]] - m.positions[t[0]];
    a += 0.5 * e1.cross(e2).z();
  }
  return a;
}

// ---------------------------------------------------------------- real files

TEST(ReadMesh, AssimpTestModelsGiveMeshes) {
  for (const char* name : {"OFF/Cube.off",
                           "OFF/Wuson.off",
                           "PLY/cube.ply",
                           "PLY/cube_binary.ply",
                           "PLY/Wuson.ply",
                           "PLY/float-color.ply",
                           "STL/Spider_binary.stl",
                           "STL/Spider_ascii.stl",
                           "STL/3DSMaxExport.STL",
                           "STL/triangle_with_two_solids.stl",
                           "OBJ/box.obj",
                           "OBJ/spider.obj",
                           "OBJ/box_UTF16BE.obj",
                           "OBJ/concave_polygon.obj",
                           "OBJ/WusonOBJ.obj",
                           "OBJ/box_without_lineending.obj",
                           "WRL/Wuson.wrl",
                           "WRL/MotionCaptureROM.WRL",
                           "3DS/RotatingCube.3DS",
                           "Collada/duck.dae",
                           "glTF2/BoxTextured-glTF/BoxTextured.gltf",
                           "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
                           "X/Testwuson.X"}) {
    SCOPED_TRACE(name);
    mm::ReadInfo info;
    const mm::TriMesh m = mm::read_mesh(kModels / name, &info);
    EXPECT_GT(m.num_faces(), 0);
    EXPECT_GT(m.num_vertices(), 2);
    EXPECT_FALSE(info.format.empty());
    const mm::MeshReport r = mm::analyze(m);
    EXPECT_EQ(r.invalid_faces, 0);
  }
}

// ReadOptions::weld_tolerance welds a triangle soup after reading, from a file and from memory.
TEST(ReadMesh, WeldToleranceWeldsASoupAfterReading) {
  const TempDir dir;
  const std::string soup =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0\nv 0 1 0\nv 0 0 1\n"
      "v 0 0 0\nv 0 0 1\nv 1 0 0\nv 1 0 0\nv 0 0 1\nv 0 1 0\n"
      "f 1 3 2\nf 4 6 5\nf 7 9 8\nf 10 12 11\n";
  write_bytes(dir / "soup.obj", soup);
  EXPECT_EQ(mm::read_mesh(dir / "soup.obj").num_vertices(), 12);
  mm::ReadInfo info;
  const mm::TriMesh welded = mm::read_mesh(dir / "soup.obj", &info, {.weld_tolerance = 0});
  EXPECT_EQ(welded.num_vertices(), 4);
  EXPECT_EQ(info.welded_vertices, 8);
  EXPECT_TRUE(mm::analyze(welded).closed());
  const mm::TriMesh from_memory = mm::read_mesh_from_memory(std::as_bytes(std::span(soup.data(), soup.size())), "obj",
                                                            "soup", nullptr, {.weld_tolerance = 0});
  EXPECT_EQ(from_memory.num_vertices(), 4);
}

TEST(ReadMesh, CubesAreClosedGenusZero) {
  for (const char* name : {"OFF/Cube.off", "PLY/cube.ply", "PLY/cube_binary.ply", "OBJ/box.obj", "3DS/RotatingCube.3DS",
                           "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}) {
    SCOPED_TRACE(name);
    const mm::TriMesh m = mm::read_mesh(kModels / name);
    EXPECT_EQ(m.num_vertices(), 8);
    EXPECT_EQ(m.num_faces(), 12);
    const mm::MeshReport r = mm::analyze(m);
    EXPECT_TRUE(r.closed());
    EXPECT_EQ(r.genus, 0);
  }
}

TEST(ReadMesh, SameModelInDifferentFormatsAgrees) {
  mm::ReadInfo ascii_info, binary_info;
  const mm::TriMesh ascii = mm::read_mesh(kModels / "STL/Spider_ascii.stl", &ascii_info);
  const mm::TriMesh binary = mm::read_mesh(kModels / "STL/Spider_binary.stl", &binary_info);
  EXPECT_EQ(ascii.num_vertices(), binary.num_vertices());
  EXPECT_EQ(ascii.num_faces(), binary.num_faces());
  EXPECT_GT(binary_info.welded_vertices, 0);  // STL repeats every corner
  EXPECT_EQ(ascii.triangles, binary.triangles);
  for (int v = 0; v < ascii.num_vertices(); ++v)
    EXPECT_NEAR((ascii.positions[v] - binary.positions[v]).norm(), 0, 1e-5);

  const mm::TriMesh off = mm::read_mesh(kModels / "OFF/Wuson.off");
  const mm::TriMesh wrl = mm::read_mesh(kModels / "WRL/Wuson.wrl");
  EXPECT_EQ(off.num_vertices(), wrl.num_vertices());
  EXPECT_EQ(off.num_faces(), wrl.num_faces());
}

TEST(ReadMesh, VrmlTransformsAssembleTheParts) {
  mm::ReadInfo info;
  const mm::TriMesh m = mm::read_mesh(kModels / "WRL/MotionCaptureROM.WRL", &info);
  EXPECT_EQ(info.meshes_merged, 24);  // one IndexedFaceSet per bone, each under its own Transform chain
  const mm::BoundingBox box = mm::bounding_box(m);
  // The figure stands about 67 units tall; untransformed bones would pile up near the origin.
  EXPECT_GT(box.max.y() - box.min.y(), 50);
}

TEST(ReadMesh, EveryInvalidAssimpModelThrowsNamingTheFile) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kModels / "invalid")) {
    const std::string file = entry.path().filename().string();
    SCOPED_TRACE(file);
    try {
      (void)mm::read_mesh(entry.path());
      ADD_FAILURE() << "no error";
    } catch (const mm::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
    ++count;
  }
  EXPECT_GE(count, 10);
}

TEST(ReadMesh, OutOfMemoryOffIsRejectedBeforeAllocating) {
  try {
    (void)mm::read_mesh(kModels / "invalid/OutOfMemory.off");
    FAIL();
  } catch (const mm::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("353535235358"), std::string::npos) << e.what();
  }
}

TEST(ReadMesh, MissingFileAndDirectory) {
  TempDir dir;
  EXPECT_THROW((void)mm::read_mesh(dir / "nope.obj"), mm::IoError);
  EXPECT_THROW((void)mm::read_mesh(dir / "nope.3ds"), mm::IoError);
  fs::create_directory(dir / "folder.ply");
  EXPECT_THROW((void)mm::read_mesh(dir / "folder.ply"), mm::IoError);
  write_bytes(dir / "empty.stl", "");
  EXPECT_THROW((void)mm::read_mesh(dir / "empty.stl"), mm::IoError);
}

// ---------------------------------------------------------------- truncation and garbage

TEST(ReadMesh, TruncatedBinaryFilesThrow) {
  TempDir dir;
  const mm::TriMesh sphere = icosphere(2);
  for (const char* ext : {"ply", "stl"}) {
    const fs::path whole = dir / (std::string("sphere.") + ext);
    mm::write_mesh(whole, sphere);
    const std::string bytes = read_bytes(whole);
    ASSERT_NO_THROW((void)mm::read_mesh(whole));
    for (const std::size_t keep : {std::size_t{0}, std::size_t{10}, std::size_t{83}, std::size_t{200}, bytes.size() / 2,
                                   bytes.size() - 20, bytes.size() - 1}) {
      SCOPED_TRACE(std::string(ext) + " cut at " + std::to_string(keep));
      const fs::path cut = dir / (std::string("cut.") + ext);
      write_bytes(cut, std::string_view(bytes).substr(0, keep));
      try {
        (void)mm::read_mesh(cut);
        ADD_FAILURE() << "no error";
      } catch (const mm::IoError& e) {
        EXPECT_NE(std::string(e.what()).find("cut."), std::string::npos) << e.what();
      }
    }
  }
}

TEST(ReadMesh, TruncationMessageCountsWhatWasThere) {
  TempDir dir;
  const mm::TriMesh sphere = icosphere(1);  // 42 vertices, 80 faces
  mm::write_mesh(dir / "s.ply", sphere);
  const std::string bytes = read_bytes(dir / "s.ply");
  const std::size_t faces_start = bytes.size() - 80 * 13;
  write_bytes(dir / "t.ply", std::string_view(bytes).substr(0, faces_start + 37 * 13 + 5));
  try {
    (void)mm::read_mesh(dir / "t.ply");
    FAIL();
  } catch (const mm::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 80 faces, file ends after 37"), std::string::npos) << e.what();
  }
}

TEST(ReadMesh, GarbageNeverCrashes) {
  std::mt19937 rng(7);
  for (const char* format : {"obj", "ply", "off", "stl", "wrl", "", "3ds", "dae"}) {
    for (int trial = 0; trial < 40; ++trial) {
      std::string bytes(1 + rng() % 600, '\0');
      for (char& c : bytes) c = static_cast<char>(rng());
      if (trial % 4 == 1) bytes = "ply\nformat ascii 1.0\n" + bytes;
      if (trial % 4 == 2) bytes = "OFF\n3 1 0\n" + bytes;
      if (trial % 4 == 3) bytes = "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { " + bytes;
      try {
        (void)from_text(bytes, format);
      } catch (const mm::IoError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("test: ", 0), 0u);
      }
    }
  }
}

// ---------------------------------------------------------------- OBJ

TEST(ReadObj, IndicesOfAllKinds) {
  const mm::TriMesh m = from_text(
      "# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\nvt 0 0\nvn 0 0 1\n"
      "g group\ns off\nusemtl x\n"
      "f 1/1/1 2/1/1 3//1\n"
      "f -4 -2 -1\n"  // relative: 1 3 4
      "l 1 2\n",
      "obj");
  ASSERT_EQ(m.num_vertices(), 4);
  ASSERT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.triangles[0], (mm::Tri{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (mm::Tri{0, 2, 3}));
}

TEST(ReadObj, NumbersParseExactly) {
  const mm::TriMesh m = from_text("v +1.5 -2e-3 3.25E+2\nv 0.1 1e308 -0\nv 0 0 1\nf 1 2 3\n", "obj");
  EXPECT_EQ(m.positions[0], mm::Vec3(1.5, -2e-3, 325));
  EXPECT_EQ(m.positions[1].x(), 0.1);
  EXPECT_EQ(m.positions[1].y(), 1e308);
}

TEST(ReadObj, NanAndInfAreKeptForValidation) {
  const mm::TriMesh m = from_text("v nan 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", "obj");
  EXPECT_TRUE(std::isnan(m.positions[0].x()));
  EXPECT_TRUE(std::isinf(m.positions[1].x()));
  EXPECT_EQ(mm::analyze(m).nonfinite_vertices, 2);
}

TEST(ReadObj, LineContinuationAndCrlf) {
  const mm::TriMesh m = from_text("v 0 0 0\r\nv 1 0 \\\r\n 0\r\nv 0 1 0\r\nf 1 \\\n 2 3\r\n", "obj");
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.positions[1], mm::Vec3(1, 0, 0));
  EXPECT_EQ(m.num_faces(), 1);
}

TEST(ReadObj, ConcavePolygonIsEarClipped) {
  // An L-shaped hexagon: a fan from vertex 1 would leave the polygon.
  const mm::TriMesh m = from_text("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 4 5 6 1 2 3\n", "obj");
  ASSERT_EQ(m.num_faces(), 4);
  EXPECT_NEAR(polygon_area_z(m), 3.0, 1e-12);
  for (const mm::Tri& t : m.triangles) {  // each triangle counter-clockwise like the polygon
    const mm::Vec3 n = (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    EXPECT_GT(n.z(), 0);
  }
}

TEST(ReadObj, ErrorsSayWhereAndWhat) {
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "obj").find("references vertex 9 of 3"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 abc 0\n", "obj").find("line 2"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 abc 0\n", "obj").find("'abc'"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "obj").find("before the first vertex"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "obj").find("index 0"), std::string::npos);
  EXPECT_NE(error_of("v 0 0\n", "obj").find("fewer than 3"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n", "obj").find("2 vertices"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "obj").find("'3x'"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999\n", "obj").find("too large"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\n", "obj").find("no triangles"), std::string::npos);
}

// ---------------------------------------------------------------- PLY

std::string ply_header(std::string_view format, std::string_view body) {
  return "ply\nformat " + std::string(format) + " 1.0\ncomment test\n" + std::string(body) + "end_header\n";
}

TEST(ReadPly, AsciiSkipsOtherElementsAndProperties) {
  const std::string text = ply_header("ascii",
                                      "element vertex 4\nproperty float x\nproperty uchar red\nproperty float y\n"
                                      "property float z\nproperty list uchar float extra\n"
                                      "element edge 1\nproperty int a\nproperty int b\n"
                                      "element face 1\nproperty uchar flags\nproperty list uchar int vertex_index\n") +
                           "0 255 0 0 2 9 9\n1 0 0 0 0\n1 1 1 0 1 5\n0 1 1 0 0\n0 1\n7 4 0 1 2 3\n";
  mm::ReadInfo info;
  const mm::TriMesh m = from_text(text, "ply", &info);
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.positions[2], mm::Vec3(1, 1, 0));
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_NEAR(polygon_area_z(m), 1.0, 1e-12);
}

TEST(ReadPly, BigEndianDoublesShortCountsExtraProperties) {
  std::string bytes = ply_header("binary_big_endian",
                                 "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                                 "property short s\nelement face 1\nproperty list ushort short vertex_indices\n"
                                 "property float quality\n");
  const auto put = [&](auto value) {
    char b[sizeof value];
    std::memcpy(b, &value, sizeof value);
    for (int i = sizeof value - 1; i >= 0; --i) bytes.push_back(b[i]);  // big-endian
  };
  const double xyz[3][3] = {{0.1, 0.2, 0.3}, {1.5, 0, -2}, {0, 1e-300, 7}};
  for (const auto& v : xyz) {
    for (const double c : v) put(c);
    put(std::int16_t{-1});
  }
  put(std::uint16_t{3});
  for (const std::int16_t i : {2, 1, 0}) put(i);
  put(1.0f);
  mm::ReadInfo info;
  const mm::TriMesh m = from_text(bytes, "ply", &info);
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.positions[0], mm::Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(m.positions[2], mm::Vec3(0, 1e-300, 7));
  ASSERT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.triangles[0], (mm::Tri{2, 1, 0}));
  EXPECT_EQ(info.encoding, "binary_big_endian");
}

TEST(ReadPly, TriangleStrips) {
  const std::string text = ply_header("ascii",
                                      "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                                      "element tristrips 1\nproperty list int int vertex_indices\n") +
                           "0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 1 0\n8 0 1 2 3 -1 1 4 3\n";
  const mm::TriMesh m = from_text(text, "ply");
  ASSERT_EQ(m.num_faces(), 3);
  for (const mm::Tri& t : m.triangles) {
    const mm::Vec3 n = (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    EXPECT_GT(n.z(), 0);  // strips alternate, triangles do not
  }
}

TEST(ReadPly, BadIndicesAndCounts) {
  const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f1 = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_NE(error_of(ply_header("ascii", v3 + f1) + verts + "3 0 1 8\n", "ply").find("references vertex 8 of 3"),
            std::string::npos);
  EXPECT_NE(error_of(ply_header("ascii", v3 + f1) + verts + "3 0 -1 2\n", "ply").find("references vertex -1"),
            std::string::npos);
  EXPECT_NE(error_of(ply_header("ascii", v3 + f1) + verts + "3 0 1\n", "ply").find("truncated"), std::string::npos);
  EXPECT_NE(error_of(ply_header("ascii", v3 + f1) + "0 0 0\n1 x 0\n", "ply").find("'x'"), std::string::npos);
  EXPECT_NE(error_of(ply_header("binary_little_endian",
                                "element vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n") +
                         "abc",
                     "ply")
                .find("truncated: expected 4000000000 vertices"),
            std::string::npos);
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 1\n", "ply").find("end_header"), std::string::npos);
  EXPECT_NE(error_of("plx\n", "ply").find("not a PLY"), std::string::npos);
  EXPECT_NE(error_of(ply_header("ascii", "element vertex 1\nproperty floot x\n"), "ply").find("unknown type"),
            std::string::npos);
}

// ---------------------------------------------------------------- OFF

TEST(ReadOff, HeaderVariantsColoursComments) {
  mm::ReadInfo info;
  const mm::TriMesh m = from_text(
      "COFF # coloured\n# counts next\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
      "1 1 0 0 0 255 255\n0 1 0 1 1 1 1\n3 0 1 2 1.0 0.0 0.0\n3 0 2 3\n",
      "off", &info);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.positions[3], mm::Vec3(0, 1, 0));

  const mm::TriMesh no_header = from_text("4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", "off");
  EXPECT_EQ(no_header.num_faces(), 2);
  EXPECT_NEAR(polygon_area_z(no_header), 1.0, 1e-12);

  const mm::TriMesh homogeneous = from_text("4OFF\n3 1 0\n2 0 0 2\n4 0 0 2\n0 2 0 2\n3 0 1 2\n", "off");
  EXPECT_EQ(homogeneous.positions[1], mm::Vec3(2, 0, 0));
}

TEST(ReadOff, Errors) {
  EXPECT_NE(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "off").find("references vertex 3 of 3"),
            std::string::npos);
  EXPECT_NE(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n# a comment long enough to pass the size check\n", "off")
                .find("truncated: expected 3 vertices"),
            std::string::npos);
  EXPECT_NE(error_of("OFF\n3 1 0\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n", "off").find("'zero'"), std::string::npos);
  EXPECT_NE(error_of("OFF BINARY\n", "off").find("binary"), std::string::npos);
  EXPECT_NE(error_of("OFF\n99999999999 1 0\n0 0 0\n", "off").find("claims"), std::string::npos);
  EXPECT_NE(error_of("XOFF\n", "off").find("unknown OFF keyword"), std::string::npos);
}

// ---------------------------------------------------------------- STL

// A binary STL of `n` triangles, `drop` bytes cut off the end; the header may claim `claimed`.
std::string binary_stl(const std::string& header80, std::uint32_t n, std::size_t drop = 0, std::uint32_t claimed = 0) {
  std::string b = header80;
  b.resize(80, ' ');
  const std::uint32_t count = claimed != 0 ? claimed : n;
  b.append(reinterpret_cast<const char*>(&count), 4);
  for (std::uint32_t t = 0; t < n; ++t) {
    const float data[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, static_cast<float>(t)};
    b.append(reinterpret_cast<const char*>(data), sizeof data);
    b.append(2, '\0');
  }
  b.resize(b.size() - drop);
  return b;
}

TEST(ReadStl, BinaryDetectedBySizeEvenWithSolidHeader) {
  mm::ReadInfo info;
  const mm::TriMesh m = from_text(binary_stl("solid but binary", 2), "stl", &info);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_vertices(), 4);  // the two triangles share (0,0,0) and (1,0,0)
  EXPECT_EQ(info.welded_vertices, 2);
  EXPECT_NE(
      error_of(binary_stl("solid but binary", 5, 7), "stl").find("truncated: expected 5 triangles, file ends after 4"),
      std::string::npos);
  EXPECT_NE(error_of(binary_stl("x", 3, 0, 1u << 30), "stl").find("truncated"), std::string::npos);
}

TEST(ReadStl, AsciiSolids) {
  const std::string facet =
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n";
  mm::ReadInfo info;
  const mm::TriMesh m = from_text("solid a\n" + facet + "endsolid a\nsolid b\n" + facet + "endsolid b\n", "stl", &info);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(info.meshes_merged, 2);
  EXPECT_NE(
      error_of("solid a\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n", "stl").find("truncated"),
      std::string::npos);
  EXPECT_NE(error_of("solid a\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 q\n", "stl").find("'q'"),
            std::string::npos);
}

// ---------------------------------------------------------------- VRML

TEST(ReadWrl, TransformsNestAndInstancesRepeat) {
  const std::string text = R"(#VRML V2.0 utf8
PROTO Unused [ field SFFloat x 1 ] { Group {} }
DEF Root Transform {
  translation 10 0 0
  children [
    Transform {
      rotation 0 0 1 1.5707963267948966
      scale 2 2 2
      children DEF Tri Shape {
        appearance Appearance { material Material { diffuseColor 1 0 0 } }
        geometry IndexedFaceSet { coord DEF C Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 -1 ] }
      }
    }
    USE Tri
  ]
}
ROUTE A.b TO C.d
)";
  mm::ReadInfo info;
  const mm::TriMesh m = from_text(text, "wrl", &info);
  EXPECT_EQ(info.meshes_merged, 2);
  ASSERT_EQ(m.num_faces(), 2);
  // First instance: scaled by 2, turned 90 degrees about z, moved by 10 in x.
  const mm::Tri& t = m.triangles[0];
  EXPECT_NEAR((m.positions[t[0]] - mm::Vec3(10, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.positions[t[1]] - mm::Vec3(10, 2, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.positions[t[2]] - mm::Vec3(8, 0, 0)).norm(), 0, 1e-12);
  // Second instance: only the outer translation; the welding shares (10,0,0).
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(info.welded_vertices, 1);
}

TEST(ReadWrl, ClockwiseAndMirroredFacesAreFlipped) {
  const auto normal_z = [](const std::string& wrapper_open, const std::string& ccw) {
    const std::string text = "#VRML V2.0 utf8\n" + wrapper_open + "Shape { geometry IndexedFaceSet { ccw " + ccw +
                             " coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0, 1 1 0 ] } coordIndex [ 0 1 3 2 ] } }" +
                             (wrapper_open.empty() ? "" : " ] }");
    const mm::TriMesh m = from_text(text, "wrl");
    EXPECT_EQ(m.num_faces(), 2);
    return polygon_area_z(m);
  };
  EXPECT_NEAR(normal_z("", "TRUE"), 1.0, 1e-12);
  EXPECT_NEAR(normal_z("", "FALSE"), -1.0, 1e-12);
  // Mirrored in x: the area flips sign as geometry, the winding is flipped to keep it consistent.
  EXPECT_NEAR(normal_z("Transform { scale -1 1 1 children [ ", "TRUE"), 1.0, 1e-12);
}

TEST(ReadWrl, Errors) {
  EXPECT_NE(error_of("#VRML V1.0 ascii\nSeparator {}\n", "wrl").find("VRML 1.0"), std::string::npos);
  EXPECT_NE(error_of("hello", "wrl").find("#VRML V2.0"), std::string::npos);
  EXPECT_NE(error_of("#VRML V2.0 utf8\nShape { geometry USE Nothing }\n", "wrl").find("'Nothing'"), std::string::npos);
  EXPECT_NE(error_of("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0 ] } "
                     "coordIndex [ 0 0 4 -1 ] } }\n",
                     "wrl")
                .find("references vertex 4 of 1"),
            std::string::npos);
  EXPECT_NE(
      error_of("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 x ] } } }\n", "wrl")
          .find("'x'"),
      std::string::npos);
  EXPECT_NE(error_of("#VRML V2.0 utf8\n" + std::string(5000, '['), "wrl").size(), 0u);
  // Exponential instancing: each group uses the previous one twice.
  std::string bomb =
      "#VRML V2.0 utf8\nDEF G0 Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, "
      "0 1 0 ] } coordIndex [ 0 1 2 ] } }\n";
  for (int i = 1; i < 60; ++i) {
    bomb += "DEF G" + std::to_string(i) + " Group { children [ USE G" + std::to_string(i - 1) + " USE G" +
            std::to_string(i - 1) + " ] }\n";
  }
  EXPECT_NE(error_of(bomb, "wrl").find("instancing"), std::string::npos);
}

// ---------------------------------------------------------------- ASE

// A one-object ASE file around a *MESH body.
std::string ase_file(const std::string& mesh_body) {
  return "*3DSMAX_ASCIIEXPORT\t200\n*GEOMOBJECT {\n\t*NODE_NAME \"Box\"\n\t*MESH {\n" + mesh_body + "\t}\n}\n";
}
const std::string kTetraBody =
    "\t\t*MESH_NUMVERTEX 4\n\t\t*MESH_NUMFACES 4\n"
    "\t\t*MESH_VERTEX_LIST {\n"
    "\t\t\t*MESH_VERTEX 0 0 0 0\n\t\t\t*MESH_VERTEX 1 1 0 0\n\t\t\t*MESH_VERTEX 2 0 1 0\n\t\t\t*MESH_VERTEX 3 0 0 1\n"
    "\t\t}\n"
    "\t\t*MESH_FACE_LIST {\n"
    "\t\t\t*MESH_FACE 0: A: 0 B: 2 C: 1 AB: 1 BC: 1 CA: 0\t *MESH_SMOOTHING 1 \t*MESH_MTLID 0\n"
    "\t\t\t*MESH_FACE 1: A: 0 B: 1 C: 3 AB: 1 BC: 1 CA: 0\t *MESH_SMOOTHING \t*MESH_MTLID 0\n"
    "\t\t\t*MESH_FACE 2:A:0 B:3 C:2\n"
    "\t\t\t*MESH_FACE    3:    A:    1 B:    2 C:    3 AB:    1 BC:    1 CA:    0\n"
    "\t\t}\n";

// Native and Assimp meshes equal up to vertex and face order: every vertex of `a` within `eps`
// of its own vertex of `b`, and the same oriented triangles through that map.
void expect_same_surface(const mm::TriMesh& a, const mm::TriMesh& b, double eps) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  std::vector<int> to_b(a.positions.size(), -1);
  std::vector<bool> taken(b.positions.size(), false);
  for (int v = 0; v < a.num_vertices(); ++v) {
    int best = -1;
    double best_d = eps;
    for (int w = 0; w < b.num_vertices(); ++w) {
      const double d = (a.positions[v] - b.positions[w]).norm();
      if (d <= best_d && !taken[w]) best = w, best_d = d;
    }
    ASSERT_GE(best, 0) << "vertex " << v << " has no counterpart";
    to_b[v] = best;
    taken[best] = true;
  }
  const auto canonical = [](mm::Tri t) {  // rotated to start at its smallest index: orientation kept
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::vector<mm::Tri> mapped, theirs;
  for (const mm::Tri& t : a.triangles) mapped.push_back(canonical({to_b[t[0]], to_b[t[1]], to_b[t[2]]}));
  for (const mm::Tri& t : b.triangles) theirs.push_back(canonical(t));
  std::sort(mapped.begin(), mapped.end());
  std::sort(theirs.begin(), theirs.end());
  EXPECT_EQ(mapped, theirs);
}

TEST(ReadAse, AgreesWithAssimpOnItsTestModels) {
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kModels / "ASE")) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || name.find("UTF16") != std::string::npos || name.ends_with(".txt")) continue;
    SCOPED_TRACE(name);
    mm::ReadInfo info;
    const mm::TriMesh native = mm::read_mesh(entry.path(), &info);
    EXPECT_EQ(info.format, "ase");  // TestFormatDetection has no extension: found by its header
    const mm::TriMesh assimp = mm::detail::read_mesh_with_assimp(entry.path());
    // Assimp reads floats and redoes each node's transform: equal to float precision.
    expect_same_surface(native, assimp, 1e-5 * mm::bounding_box(native).diagonal());
    EXPECT_NEAR(mm::signed_volume(native), mm::signed_volume(assimp), 1e-5 * std::abs(mm::signed_volume(native)));
    ++checked;
  }
  EXPECT_GE(checked, 13);
  mm::ReadInfo info;
  const mm::TriMesh man = mm::read_mesh(kModels / "ASE/MotionCaptureROM.ase", &info);
  EXPECT_EQ(info.meshes_merged, 26);
  EXPECT_EQ(man.num_faces(), 2016);
}

TEST(ReadAse, Utf16ReadsAsAscii) {  // Assimp finds no mesh in these
  const mm::TriMesh ascii = mm::read_mesh(kModels / "ASE/ThreeCubesGreen.ASE");
  for (const char* name : {"ASE/ThreeCubesGreen_UTF16BE.ASE", "ASE/ThreeCubesGreen_UTF16LE.ASE"}) {
    const mm::TriMesh m = mm::read_mesh(kModels / name);
    EXPECT_EQ(m.triangles, ascii.triangles) << name;
    EXPECT_EQ(m.positions, ascii.positions) << name;
  }
}

TEST(ReadAse, ObjectsInGroupsMergedOtherBlocksSkipped) {
  const std::string tetra = ase_file(kTetraBody);
  mm::ReadInfo one;
  const mm::TriMesh m = from_text(tetra, "ase", &one);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 4);
  EXPECT_TRUE(mm::analyze(m).closed());
  EXPECT_GT(mm::signed_volume(m), 0);  // faces as listed: outward here
  EXPECT_EQ(one.meshes_merged, 1);

  // Materials with braces in strings, normals, an animation with its own *MESH, a helper, and two
  // objects in a group sharing the tetrahedron's vertices (welded).
  const std::string text =
      "*3DSMAX_ASCIIEXPORT 200\n*COMMENT \"{ not a block\"\n"
      "*MATERIAL_LIST {\n *MATERIAL 0 {\n  *MATERIAL_NAME \"a } b\"\n  *BITMAP \"C:\\maps\\\"\n }\n}\n"
      "*HELPEROBJECT {\n *NODE_NAME \"Dummy\"\n *BOUNDINGBOX_MIN 0 0 0\n}\n"
      "*GROUP \"pair\" {\n" +
      tetra.substr(tetra.find("*GEOMOBJECT")) + "*GROUP \"inner\" {\n" + tetra.substr(tetra.find("*GEOMOBJECT")) +
      "}\n}\n"
      "*GEOMOBJECT {\n *NODE_NAME \"Points\"\n *MESH {\n  *MESH_NUMVERTEX 1\n  *MESH_NUMFACES 0\n"
      "  *MESH_VERTEX_LIST {\n   *MESH_VERTEX 0 5 5 5\n  }\n  *MESH_NORMALS {\n   *MESH_FACENORMAL 0 0 0 1\n  }\n }\n"
      " *MESH_ANIMATION {\n  *MESH {\n   *MESH_NUMVERTEX 0\n  }\n }\n}\n";
  mm::ReadInfo info;
  const mm::TriMesh merged = from_text(text, "ase", &info);
  EXPECT_EQ(merged.num_faces(), 8);
  EXPECT_EQ(info.meshes_merged, 2);
  EXPECT_EQ(info.welded_vertices, 4);
  EXPECT_EQ(merged.num_vertices(), 4);  // the point object, without faces, adds nothing
  EXPECT_NE(std::find(info.notes.begin(), info.notes.end(), "merged 2 objects"), info.notes.end());
  EXPECT_NE(std::find(info.notes.begin(), info.notes.end(), "skipped 1 object without faces"), info.notes.end());
  // Found by content too.
  EXPECT_EQ(from_text(tetra, "").num_faces(), 4);
}

TEST(ReadAse, ErrorsSayWhereAndWhat) {
  const auto error = [](const std::string& text) { return error_of(text, "ase"); };
  const auto body_with = [](const std::string& from, const std::string& to) {
    std::string b = kTetraBody;
    const std::size_t at = b.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return ase_file(b.replace(at, from.size(), to));
  };
  EXPECT_NE(error("*3DSMAX_ASCIIEXPORT 200\n").find("no faces"), std::string::npos);
  EXPECT_NE(error("hello").find("*3DSMAX_ASCIIEXPORT"), std::string::npos);
  // Line numbers count from 1; the tetrahedron's vertex list starts on line 7.
  EXPECT_NE(
      error(body_with("*MESH_VERTEX 1 1 0 0", "*MESH_VERTEX 1 1 x 0")).find("line 9: expected a coordinate, found 'x'"),
      std::string::npos)
      << error(body_with("*MESH_VERTEX 1 1 0 0", "*MESH_VERTEX 1 1 x 0"));
  EXPECT_NE(error(body_with("C: 3 AB", "C: 7 AB")).find("face 1 references vertex 7 of 4"), std::string::npos);
  EXPECT_NE(error(body_with("*MESH_VERTEX 3 0 0 1", "*MESH_VERTEX 4 0 0 1")).find("vertex number 4 of 4"),
            std::string::npos);
  EXPECT_NE(error(body_with("*MESH_VERTEX 3 0 0 1", "*MESH_VERTEX 2 0 0 1")).find("given twice"), std::string::npos);
  EXPECT_NE(error(body_with("*MESH_NUMFACES 4", "*MESH_NUMFACES 5")).find("line 6: *MESH_NUMFACES says 5 but 4"),
            std::string::npos);
  EXPECT_NE(error(body_with("*MESH_NUMVERTEX 4", "*MESH_NUMVERTEX -4")).find("expects a count"), std::string::npos);
  EXPECT_NE(error(body_with("B: 2 C: 1", "B: 2 D: 1")).find("expected 'C:'"), std::string::npos);
  // A count is not trusted for a reservation: two billion vertices claimed, four given.
  EXPECT_NE(error(body_with("*MESH_NUMVERTEX 4", "*MESH_NUMVERTEX 2000000000")).find("says 2000000000 but 4"),
            std::string::npos);
  EXPECT_NE(error(body_with("*MESH_NUMVERTEX 4", "*MESH_NUMVERTEX 99999999999")).find("expects a count"),
            std::string::npos);
  const std::string whole = ase_file(kTetraBody);
  for (const std::size_t keep : {whole.size() - 3, whole.find("*MESH_FACE 2"), whole.find("B: 2 C: 1") + 3}) {
    SCOPED_TRACE(keep);
    EXPECT_NE(error(whole.substr(0, keep)).find("truncated"), std::string::npos) << error(whole.substr(0, keep));
  }
  EXPECT_NE(error(whole + "}\n").find("line 21: unbalanced '}'"), std::string::npos) << error(whole + "}\n");
  EXPECT_NE(error("*3DSMAX_ASCIIEXPORT 200\n*COMMENT \"open\n").find("line 2: unterminated string"), std::string::npos);
  std::string deep = "*3DSMAX_ASCIIEXPORT 200\n";
  for (int i = 0; i < 300; ++i) deep += "*GROUP \"g\" {\n";
  EXPECT_NE(error(deep).find("deeper than 256"), std::string::npos);
  // The fuzzer's file that crashed Assimp: a material block with a face list's lines in it.
  try {
    (void)mm::read_mesh(kFuzz / "assimp-ase-segfault.ase");
    FAIL();
  } catch (const mm::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("assimp-ase-segfault.ase: line 26: unbalanced '}'"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------- dispatch

TEST(ReadMesh, FormatFromContentWhenTheExtensionIsMissing) {
  TempDir dir;
  const mm::TriMesh sphere = icosphere(1);
  for (const char* ext : {"ply", "off", "stl", "wrl"}) {
    SCOPED_TRACE(ext);
    mm::write_mesh(dir / "sphere", sphere, {.format = ext});
    mm::ReadInfo info;
    const mm::TriMesh m = mm::read_mesh(dir / "sphere", &info);
    EXPECT_EQ(info.format, ext);
    EXPECT_EQ(m.num_faces(), sphere.num_faces());
  }
  EXPECT_EQ(mm::read_mesh(kModels / "OFF/formatDetection").num_faces(), 12);
  EXPECT_EQ(mm::read_mesh(kModels / "STL/formatDetection").num_faces(), 1);
}

TEST(ReadMesh, AssimpPathAgreesWithNativeReaders) {
  TempDir dir;
  const mm::TriMesh sphere = icosphere(2);
  for (const char* ext : {"obj", "ply", "off", "stl"}) {
    SCOPED_TRACE(ext);
    const fs::path file = dir / (std::string("s.") + ext);
    mm::write_mesh(file, sphere);
    mm::ReadInfo info;
    const mm::TriMesh native = mm::read_mesh(file);
    const mm::TriMesh assimp = mm::detail::read_mesh_with_assimp(file, &info);
    EXPECT_EQ(native.num_vertices(), assimp.num_vertices());
    EXPECT_EQ(native.num_faces(), assimp.num_faces());
    EXPECT_NEAR(mm::surface_area(native), mm::surface_area(assimp), 1e-5);
    EXPECT_NEAR(mm::signed_volume(native), mm::signed_volume(assimp), 1e-5);
  }
}

// ---------------------------------------------------------------- Assimp in a child process

// The IoError message of reading `path` within a 0.3 GB budget (the time budget only guards
// against a hang: first touches of fresh pages are slow here, 3-5 s per GB on a loaded machine).
std::string budgeted_error(const fs::path& path, bool force_assimp = false) {
  const mm::ReadOptions budget{.importer_memory_bytes = 300'000'000, .importer_seconds = 300};
  try {
    if (force_assimp) {
      (void)mm::detail::read_mesh_with_assimp(path, nullptr, budget);
    } else {
      (void)mm::read_mesh(path, nullptr, budget);
    }
  } catch (const mm::IoError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadMesh, FuzzerFindingsInAssimpAreOneLineErrors) {
  // Without the budget: 19 GB for 20 s, and 12 GB for 45 s.
  for (const auto& [name, problem] : {std::pair{"assimp-dae-19gb.dae", "the importer needed more than 0.3 GB"},
                                      std::pair{"assimp-q3o-12gb.q3o", "the importer needed more than 0.3 GB"}}) {
    const std::string message = budgeted_error(kFuzz / name);
    EXPECT_EQ(message, (kFuzz / name).string() + ": " + problem);
  }
  // The ASE file no longer reaches Assimp; forced there, its crash stays in the child.
  EXPECT_EQ(budgeted_error(kFuzz / "assimp-ase-segfault.ase", true),
            (kFuzz / "assimp-ase-segfault.ase").string() + ": the importer crashed on it (signal 11: SIGSEGV)");
  // From memory, the same isolation.
  const std::string dae = read_bytes(kFuzz / "assimp-dae-19gb.dae");
  try {
    (void)mm::read_mesh_from_memory(std::as_bytes(std::span(dae.data(), dae.size())), "dae", "bytes", nullptr,
                                    {.importer_memory_bytes = 500'000'000, .importer_seconds = 300});
    FAIL();
  } catch (const mm::IoError& e) {
    EXPECT_STREQ(e.what(), "bytes: the importer needed more than 0.5 GB");
  }
}

TEST(ReadMesh, DefaultImporterBudgetScalesWithTheFile) {
  EXPECT_EQ(mm::default_importer_memory(0), 1'000'000'000u);
  EXPECT_EQ(mm::default_importer_memory(75'263), 1'000'000'000u);
  EXPECT_EQ(mm::default_importer_memory(2'000'000), 4'000'000'000u);
  EXPECT_EQ(mm::default_importer_memory(std::uint64_t{1} << 40), 8'000'000'000u);
  EXPECT_EQ(mm::default_importer_seconds(1000), 30.0);
  EXPECT_EQ(mm::default_importer_seconds(100'000'000), 500.0);
  // A .gltf counts with its buffer files (a sparse 3 GB one here); data: URIs and other files do not.
  TempDir dir;
  write_bytes(
      dir / "scene.gltf",
      R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "big.bin"}, {"uri": "data:,abc"}, {"byteLength": 1}]})");
  const std::uint64_t json_bytes = fs::file_size(dir / "scene.gltf");
  { std::ofstream(dir / "big.bin", std::ios::binary); }
  fs::resize_file(dir / "big.bin", 3'000'000'000);
  EXPECT_EQ(mm::detail::import_input_bytes(dir / "scene.gltf", "gltf"), json_bytes + 3'000'000'000);
  EXPECT_EQ(mm::detail::import_input_bytes(dir / "big.bin", "bin"), 3'000'000'000u);
  write_bytes(dir / "bad.gltf", "{ not json");
  EXPECT_EQ(mm::detail::import_input_bytes(dir / "bad.gltf", "gltf"), 10u);
}

// What import_in_child makes of an import that does `what` (its error message, "" for none).
template <class Import>
std::string child_error(Import&& what,
                        mm::detail::ImporterBudget budget = {.memory_bytes = 200'000'000, .seconds = 20}) {
  mm::ReadInfo info;
  try {
    (void)mm::detail::import_in_child(what, budget, info);
  } catch (const mm::detail::FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(ImportInChild, CrashesOverrunsAndTimeoutsAreErrors) {
  EXPECT_EQ(child_error([](mm::ReadInfo&) -> mm::TriMesh { std::abort(); }),
            "the importer crashed on it (signal 6: SIGABRT)");
  EXPECT_EQ(child_error([](mm::ReadInfo&) -> mm::TriMesh {
              std::raise(SIGSEGV);
              return {};
            }),
            "the importer crashed on it (signal 11: SIGSEGV)");
  EXPECT_EQ(child_error(
                [](mm::ReadInfo&) -> mm::TriMesh {
                  for (;;) ::pause();
                },
                {.memory_bytes = 200'000'000, .seconds = 0.3}),
            "the importer took more than 0.3 s");
  // Memory touched in 16 MB blocks until 4 GB: stopped at 0.2 GB.
  EXPECT_EQ(child_error([](mm::ReadInfo&) -> mm::TriMesh {
              std::vector<std::unique_ptr<char[]>> blocks;
              for (int i = 0; i < 256; ++i) {
                blocks.emplace_back(new char[16 << 20]);
                std::memset(blocks.back().get(), i, 16 << 20);
              }
              return {};
            }),
            "the importer needed more than 0.2 GB");
  EXPECT_EQ(child_error([](mm::ReadInfo&) -> mm::TriMesh { mm::detail::fail("line 3: no\nsecond line"); }),
            "line 3: no second line");
  EXPECT_EQ(child_error([](mm::ReadInfo&) -> mm::TriMesh { ::_exit(0); }), "the importer's answer was malformed");
  EXPECT_EQ(child_error([](mm::ReadInfo&) -> mm::TriMesh { ::_exit(5); }), "the importer failed (exit status 5)");
}

// A child forked by another thread inherits this import's pipe for a moment; the import still
// ends when its own child does (not when every copy of the pipe is closed).
TEST(ImportInChild, ConcurrentImportsDoNotWaitForEachOther) {
  const auto triangle = [] {
    mm::TriMesh m;
    m.positions.resize(3, mm::Vec3::Zero());
    m.triangles.push_back({0, 1, 2});
    return m;
  };
  std::string slow_error = "not run";
  std::thread slow([&] {
    ::usleep(100'000);  // forks while the quick import's child is running
    slow_error = child_error(
        [&](mm::ReadInfo&) {
          ::usleep(2'500'000);
          return triangle();
        },
        {.memory_bytes = 200'000'000, .seconds = 20});
  });
  const std::string quick_error = child_error(
      [&](mm::ReadInfo&) {
        ::usleep(300'000);
        return triangle();
      },
      {.memory_bytes = 200'000'000, .seconds = 1.5});
  slow.join();
  EXPECT_EQ(quick_error, "");
  EXPECT_EQ(slow_error, "");
}

TEST(ImportInChild, ALargeMeshComesBackIntact) {
  const mm::TriMesh sphere = icosphere(6);  // 40,962 vertices, 81,920 faces: 1.9 MB, many pipe buffers
  mm::ReadInfo info;
  const mm::TriMesh back = mm::detail::import_in_child(
      [&](mm::ReadInfo& i) {
        i.format = "test";
        i.meshes_merged = 3;
        i.welded_vertices = 7;
        i.notes = {"one", "two"};
        return sphere;
      },
      {.memory_bytes = 1'000'000'000, .seconds = 60}, info);
  EXPECT_EQ(back.positions, sphere.positions);
  EXPECT_EQ(back.triangles, sphere.triangles);
  EXPECT_EQ(info.format, "test");
  EXPECT_EQ(info.meshes_merged, 3);
  EXPECT_EQ(info.welded_vertices, 7);
  EXPECT_EQ(info.notes, (std::vector<std::string>{"one", "two"}));
}

TEST(ReadMesh, ReadableFormats) {
  const auto formats = mm::readable_formats();
  for (const char* f : {"obj", "ply", "off", "stl", "wrl", "ase", "3ds", "dae", "gltf", "glb", "fbx"}) {
    EXPECT_NE(std::find(formats.begin(), formats.end(), f), formats.end()) << f;
  }
  EXPECT_TRUE(std::is_sorted(formats.begin(), formats.end()));
}

}  // namespace
