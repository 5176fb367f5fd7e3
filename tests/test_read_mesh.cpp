// Tests of io/read_mesh.h: the native readers, the Assimp path, and the errors bad files give.
#include "multimorph/io/read_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <unistd.h>

#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/write_mesh.h"
#include "test_meshes.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;

namespace {

const fs::path kModels = MM_ASSIMP_MODELS_DIR;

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
  for (const char* name :
       {"OFF/Cube.off", "OFF/Wuson.off", "PLY/cube.ply", "PLY/cube_binary.ply", "PLY/Wuson.ply", "PLY/float-color.ply",
        "STL/Spider_binary.stl", "STL/Spider_ascii.stl", "STL/3DSMaxExport.STL", "STL/triangle_with_two_solids.stl",
        "OBJ/box.obj", "OBJ/spider.obj", "OBJ/box_UTF16BE.obj", "OBJ/concave_polygon.obj", "OBJ/WusonOBJ.obj",
        "OBJ/box_without_lineending.obj", "WRL/Wuson.wrl", "WRL/MotionCaptureROM.WRL", "3DS/RotatingCube.3DS",
        "Collada/duck.dae", "glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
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
  for (int v = 0; v < ascii.num_vertices(); ++v) EXPECT_NEAR((ascii.positions[v] - binary.positions[v]).norm(), 0, 1e-5);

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
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "obj").find("references vertex 9 of 3"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 abc 0\n", "obj").find("line 2"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 abc 0\n", "obj").find("'abc'"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "obj").find("before the first vertex"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "obj").find("index 0"), std::string::npos);
  EXPECT_NE(error_of("v 0 0\n", "obj").find("fewer than 3"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n", "obj").find("2 vertices"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "obj").find("'3x'"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999\n", "obj").find("too large"),
            std::string::npos);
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
                .find("truncated: expected 3 vertices"), std::string::npos);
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
  EXPECT_NE(error_of(binary_stl("solid but binary", 5, 7), "stl").find("truncated: expected 5 triangles, file ends after 4"),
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
  EXPECT_NE(error_of("solid a\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n", "stl").find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of("solid a\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 q\n", "stl").find("'q'"), std::string::npos);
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
    const std::string text = "#VRML V2.0 utf8\n" + wrapper_open +
                             "Shape { geometry IndexedFaceSet { ccw " + ccw +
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
  EXPECT_NE(error_of("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 x ] } } }\n",
                     "wrl")
                .find("'x'"),
            std::string::npos);
  EXPECT_NE(error_of("#VRML V2.0 utf8\n" + std::string(5000, '['), "wrl").size(), 0u);
  // Exponential instancing: each group uses the previous one twice.
  std::string bomb = "#VRML V2.0 utf8\nDEF G0 Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, "
                     "0 1 0 ] } coordIndex [ 0 1 2 ] } }\n";
  for (int i = 1; i < 60; ++i) {
    bomb += "DEF G" + std::to_string(i) + " Group { children [ USE G" + std::to_string(i - 1) + " USE G" +
            std::to_string(i - 1) + " ] }\n";
  }
  EXPECT_NE(error_of(bomb, "wrl").find("instancing"), std::string::npos);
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

TEST(ReadMesh, ReadableFormats) {
  const auto formats = mm::readable_formats();
  for (const char* f : {"obj", "ply", "off", "stl", "wrl", "3ds", "dae", "gltf", "glb", "fbx"}) {
    EXPECT_NE(std::find(formats.begin(), formats.end(), f), formats.end()) << f;
  }
  EXPECT_TRUE(std::is_sorted(formats.begin(), formats.end()));
}

}  // namespace
