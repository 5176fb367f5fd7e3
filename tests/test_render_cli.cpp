// End-to-end tests of `multimorph render`: a mesh, a blend of a set, sheets, exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/shapes/shapes.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;

namespace mm::test {
namespace {

struct Dir {
  fs::path dir;
  explicit Dir(const std::string& name) : dir(mm::test::scratch_root("render_cli") / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  [[nodiscard]] std::string operator()(const std::string& file) const { return "'" + (dir / file).string() + "'"; }
  [[nodiscard]] std::string bytes(const std::string& file) const { return slurp(dir / file); }
};

bool is_png(const std::string& bytes) { return bytes.size() > 8 && bytes.substr(1, 3) == "PNG"; }

void write_set(const Dir& d) {
  const TriMesh s = make_shape("sphere", {.resolution = 10});
  std::vector<TriMesh> meshes(3, s);
  for (Vec3& p : meshes[1].positions) p.x() *= 1.6;
  for (Vec3& p : meshes[2].positions) p.y() *= 0.5;
  write_set_glb(d.dir / "set.glb", make_compatible_set(meshes, {"round", "wide", "flat"}));
}

TEST(RenderCli, HelpListsTheOptions) {
  const CliResult h = run_cli("render --help");
  EXPECT_EQ(h.exit_code, 0);
  for (const char* o : {"--size", "--view", "--wireframe", "--color", "--background", "--overlay", "--weights",
                        "--polygon", "--tetra", "--polyhedron", "--csv", "--mask", "--sheet", "--grid", "--timings"})
    EXPECT_NE(h.out.find(o), std::string::npos) << o;
}

TEST(RenderCli, RendersAMeshDeterministically) {
  const Dir d("mesh");
  write_mesh(d.dir / "g.obj", make_shape("letter_g", {.resolution = 16}));
  CliResult r = run_cli("render " + d("g.obj") + " -o " + d("a.png") + " --size 160x120 --view 10,30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote"), std::string::npos);
  ASSERT_TRUE(is_png(d.bytes("a.png")));
  r = run_cli("render " + d("g.obj") + " -o " + d("b.png") + " --size 160x120 --view 10,30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(d.bytes("a.png"), d.bytes("b.png"));
  r = run_cli("render " + d("g.obj") + " -o " + d("w.png") + " --size 160x120 --view 10,30 --wireframe");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(d.bytes("a.png"), d.bytes("w.png"));
  r = run_cli("render " + d("g.obj") + " -o " + d("c.png") +
              " --size 160x120 --view 10,30 --color '#3060c0' --background 0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(d.bytes("a.png"), d.bytes("c.png"));
  r = run_cli("render " + d("g.obj") + " -o " + d("o.png") + " --size 160x120 --overlay " + d("g.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("overlay"), std::string::npos);
}

// --frame-box frames a given box: the shape's own bounding box gives the default picture, a
// larger one another; a box that is not one, or a sheet, is refused.
TEST(RenderCli, FrameBoxFramesTheGivenBox) {
  const Dir d("frame_box");
  const TriMesh g = make_shape("letter_g", {.resolution = 12});
  write_mesh(d.dir / "g.obj", g);
  const BoundingBox b = bounding_box(g);
  const auto box = [](const Vec3& lo, const Vec3& hi) {
    char text[256];
    std::snprintf(text, sizeof text, " --frame-box %.17g,%.17g,%.17g,%.17g,%.17g,%.17g", lo.x(), lo.y(), lo.z(), hi.x(),
                  hi.y(), hi.z());
    return std::string(text);
  };
  const std::string render = "render " + d("g.obj") + " --size 120x90 -o ";
  ASSERT_EQ(run_cli(render + d("own.png")).exit_code, 0);
  CliResult r = run_cli(render + d("box.png") + box(b.min, b.max));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(d.bytes("own.png"), d.bytes("box.png"));
  r = run_cli(render + d("big.png") + box(b.min - b.max, 2 * b.max));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(d.bytes("own.png"), d.bytes("big.png"));
  for (const std::string& bad :
       {box(b.max, b.min), std::string(" --frame-box 0,0,0,1,1"), std::string(" --frame-box 0,0,0,0,0,0")}) {
    r = run_cli(render + d("bad.png") + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << r.err;
  }
  write_set(d);
  r = run_cli("render " + d("set.glb") + " --sheet pairs -o " + d("s.png") + " --frame-box 0,0,0,1,1,1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "bad.png"));
}

// The extension names the format: .jpg/.jpeg are JPEG, .png PNG, anything else refused before work.
TEST(RenderCli, WritesJpegForJpgAndRefusesOtherExtensions) {
  const Dir d("jpeg");
  write_mesh(d.dir / "g.obj", make_shape("letter_g", {.resolution = 8}));
  CliResult r = run_cli("render " + d("g.obj") + " -o " + d("a.JPG") + " --size 160x120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string jpeg = d.bytes("a.JPG");
  ASSERT_GT(jpeg.size(), 4u);
  EXPECT_EQ(jpeg.substr(0, 3), "\xFF\xD8\xFF");  // JPEG's start of image
  EXPECT_EQ(jpeg.substr(jpeg.size() - 2), "\xFF\xD9");
  write_set(d);
  r = run_cli("render " + d("set.glb") + " --sheet polygon --grid 3 --size 64x64 -o " + d("sheet.jpeg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(d.bytes("sheet.jpeg").substr(0, 3), "\xFF\xD8\xFF");
  r = run_cli("render " + d("set.glb") + " --size 64x64 -o " + d("base.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("none given: round (the base) alone"), std::string::npos) << r.out;
  r = run_cli("render " + d("g.obj") + " -o " + d("a.bmp"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a.bmp: an image is written as .png or .jpg/.jpeg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "a.bmp"));
}

TEST(RenderCli, RendersASetBlendAndSheets) {
  const Dir d("set");
  write_set(d);
  CliResult r = run_cli("render " + d("set.glb") + " -o " + d("b.png") + " --size 100x80 --weights 0,1,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wide=1"), std::string::npos) << r.out;
  r = run_cli("render " + d("set.glb") + " -o " + d("p.png") + " --size 100x80 --polygon 0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(d.bytes("b.png"), d.bytes("p.png"));
  r = run_cli("render " + d("set.glb") + " -o " + d("s.png") + " --sheet polygon --grid 3 --size 48x48");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("144x144"), std::string::npos) << r.out;
  r = run_cli("render " + d("set.glb") + " -o " + d("q.png") + " --sheet pairs --grid 4 --size 40x30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("160x90"), std::string::npos) << r.out;
  EXPECT_TRUE(is_png(d.bytes("q.png")));
  r = run_cli("render " + d("set.glb") + " -o " + d("e.png") + " --sheet pairs --grid 4 --size 40x30 --frame each");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("render " + d("set.glb") + " -o " + d("c.png") + " --sheet pairs --grid 4 --size 40x30 --frame common");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(d.bytes("e.png"), d.bytes("c.png"));  // the objects differ in size: each tile framed on its own
  r = run_cli("render " + d("set.glb") + " -o " + d("x.png") + " --weights 0,1,0 --frame each");
  EXPECT_EQ(r.exit_code, 2) << "--frame needs --sheet";
}

TEST(RenderCli, TakesTheWeightOptionsOfBlend) {
  const Dir d("weights");
  const TriMesh s = make_shape("sphere", {.resolution = 10});
  std::vector<TriMesh> meshes(4, s);
  for (int i = 1; i < 4; ++i)
    for (Vec3& p : meshes[i].positions) p[i - 1] *= 1.0 + 0.5 * i;  // not a sphere at the centre either
  write_set_glb(d.dir / "four.glb", make_compatible_set(meshes, {"round", "x", "y", "z"}));
  const std::string set = d("four.glb"), size = " --size 80x60 --mode average";
  CliResult r = run_cli("render " + set + " -o " + d("vertex.png") + size + " --tetra 0,0,1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tetrahedron"), std::string::npos) << r.out;
  r = run_cli("render " + set + " -o " + d("round.png") + size + " --weights 1,0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(d.bytes("vertex.png") == d.bytes("round.png"));  // object 0 sits at (0, 0, 1)
  r = run_cli("render " + set + " -o " + d("centre.png") + size + " --tetra 0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("round=0.25 x=0.25 y=0.25 z=0.25"), std::string::npos) << r.out;
  EXPECT_TRUE(d.bytes("centre.png") != d.bytes("round.png"));
  r = run_cli("render " + set + " -o " + d("solid.png") + size + " --polyhedron 0,0,0 --coords mean-value");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(d.dir / "table.csv") << "a,b,c,d\n1,2,3,4\n0,0,5,0\n";
  r = run_cli("render " + set + " -o " + d("csv.png") + size + " --csv " + d("table.csv") +
              " --row 1 --columns a,b,c,d --raw");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("record 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("y=5"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("render " + set + " -o " + d("x.png") + " --tetra 0,0,1 --weights 1,0,0,0").exit_code, 2);
  EXPECT_EQ(run_cli("render " + set + " -o " + d("x.png") + " --tetra 0,0,1 --sheet pairs").exit_code, 2);
  EXPECT_EQ(run_cli("render " + d("round.png") + " -o " + d("x.png") + " --tetra 0,0,1").exit_code, 2);  // not a set
  write_set(d);
  r = run_cli("render " + d("set.glb") + " -o " + d("x.png") + " --tetra 0,0,1");  // 3 objects
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exactly 4 objects"), std::string::npos) << r.err;
}

TEST(RenderCli, TimingsNameTheStages) {
  const Dir d("timings");
  write_mesh(d.dir / "s.obj", make_shape("sphere", {.resolution = 12}));
  const CliResult r = run_cli("render " + d("s.obj") + " -o " + d("s.png") + " --size 64x48 --timings");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* stage : {"stages: read", "corner normals", "ray-tracing structure", "rays and shading", "encoding"})
    EXPECT_NE(r.out.find(stage), std::string::npos) << stage << "\n" << r.out;
}

TEST(RenderCli, BadInputGetsTheDocumentedExitCodes) {
  const Dir d("bad");
  write_mesh(d.dir / "s.obj", make_shape("sphere", {.resolution = 6}));
  write_set(d);
  const std::string s = d("s.obj"), o = " -o " + d("x.png");
  EXPECT_EQ(run_cli("render " + s).exit_code, 2);  // no -o
  EXPECT_EQ(run_cli("render " + s + o + " --size 12").exit_code, 2);
  EXPECT_EQ(run_cli("render " + s + o + " --size 0x10").exit_code, 2);
  EXPECT_EQ(run_cli("render " + s + o + " --view 10").exit_code, 2);
  EXPECT_EQ(run_cli("render " + s + o + " --view 0,90").exit_code, 2);
  EXPECT_EQ(run_cli("render " + s + o + " --color red").exit_code, 2);
  EXPECT_EQ(run_cli("render " + s + o + " --weights 1").exit_code, 2);  // not a set
  EXPECT_EQ(run_cli("render " + d("set.glb") + o + " --weights 1,2,3,4").exit_code, 2);
  EXPECT_EQ(run_cli("render " + d("set.glb") + o + " --sheet polygon --grid 1").exit_code, 2);
  EXPECT_EQ(run_cli("render " + d("set.glb") + o + " --sheet round").exit_code, 2);
  EXPECT_EQ(run_cli("render " + s + " -o " + s).exit_code, 2);  // would overwrite the input
  EXPECT_EQ(run_cli("render " + d("missing.obj") + o).exit_code, 3);
  EXPECT_EQ(run_cli("render " + s + " -o " + d("no/such/dir/x.png")).exit_code, 3);
  {
    std::ofstream f(d.dir / "nan.obj");
    f << "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n";
  }
  EXPECT_EQ(run_cli("render " + d("nan.obj") + o).exit_code, 4);
  EXPECT_FALSE(fs::exists(d.dir / "x.png"));
}

}  // namespace
}  // namespace mm::test
