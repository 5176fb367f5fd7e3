// End-to-end tests of `multimorph blend`: weights from every source, modes, masks, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "multimorph/blend/blend.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace mm::test {
namespace {

// The same mesh with its vertices moved: compatible by construction.
struct Files {
  fs::path dir;
  std::vector<TriMesh> meshes;
  std::vector<std::string> paths;  // quoted for the shell
  [[nodiscard]] std::string args(int count) const {
    std::string s;
    for (int i = 0; i < count; ++i) s += paths[i] + " ";
    return s;
  }
  [[nodiscard]] std::string out(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
};

Files make_files(const std::string& name, int count = 4) {
  Files f;
  f.dir = mm::test::scratch_root("blend_cli") / name;
  fs::remove_all(f.dir);
  fs::create_directories(f.dir);
  const TriMesh base = grid_torus(12, 8);
  const char* names[] = {"base", "up", "wide", "twist", "five", "six"};
  for (int i = 0; i < count; ++i) {
    TriMesh m = base;
    for (int v = 0; v < m.num_vertices(); ++v) {
      Vec3& p = m.positions[v];
      if (i == 1) p.z() += 0.5 + 0.01 * v;
      if (i == 2) p.x() *= 1.5;
      if (i == 3) p = Vec3(p.x() - 0.2 * p.y(), p.y() + 0.2 * p.x(), p.z());
      if (i >= 4) p *= 1.0 + 0.1 * i;
    }
    const fs::path path = f.dir / (std::string(names[i]) + ".obj");
    write_mesh(path, m);
    f.meshes.push_back(m);
    f.paths.push_back("'" + path.string() + "'");
  }
  return f;
}

TriMesh read(const Files& f, const std::string& name) { return read_mesh(f.dir / name); }

TEST(BlendCli, HelpListsTheWeightSources) {
  const CliResult h = run_cli("blend --help");
  EXPECT_EQ(h.exit_code, 0);
  for (const char* o : {"--weights", "--polygon", "--tetra", "--polyhedron", "--csv", "--mode", "--base", "--mask"})
    EXPECT_NE(h.out.find(o), std::string::npos) << o;
}

TEST(BlendCli, WeightOneReproducesATargetAndZeroTheBase) {
  const Files f = make_files("one");
  CliResult r = run_cli("blend " + f.args(3) + "--weights 0,1,0 -o " + f.out("a.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(f, "a.obj").positions, f.meshes[1].positions);
  EXPECT_NE(r.out.find("weights (relative, base base): base=0 (base, ignored) up=1 wide=0"), std::string::npos)
      << r.out;
  r = run_cli("blend " + f.args(3) + "--weights wide=0 -o " + f.out("b.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(f, "b.obj").positions, f.meshes[0].positions);
  EXPECT_EQ(read(f, "b.obj").triangles, f.meshes[0].triangles);
}

TEST(BlendCli, ModesBaseAndShortLists) {
  const Files f = make_files("modes");
  // relative with base 'wide' and N-1 weights (for base, up, twist... in order, skipping the base)
  CliResult r = run_cli("blend " + f.args(3) + "--base wide --weights 0,1 -o " + f.out("r.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(f, "r.obj").positions, f.meshes[1].positions);
  // average of (1, 1, 0) = mean of the first two
  r = run_cli("blend " + f.args(3) + "--mode average --weights 1,1,0 -o " + f.out("avg.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh avg = read(f, "avg.obj");
  for (int v = 0; v < avg.num_vertices(); ++v)
    EXPECT_LE((avg.positions[v] - 0.5 * (f.meshes[0].positions[v] + f.meshes[1].positions[v])).norm(), 1e-12);
  r = run_cli("blend " + f.args(3) + "--mode mean -o " + f.out("mean.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("every object 1/3"), std::string::npos) << r.out;
  r = run_cli("blend " + f.args(3) + "--mode average --weights 1,-1,0 -o " + f.out("zero.obj"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sum of the weights"), std::string::npos) << r.err;
}

TEST(BlendCli, PolygonTetraAndPolyhedron) {
  const Files f = make_files("spaces", 6);
  // vertex 1 of the triangle (angle 210°) is object 1
  CliResult r = run_cli("blend " + f.args(3) + "--polygon=-0.8660254037844386,-0.5 -o " + f.out("p.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh p = read(f, "p.obj");
  for (int v = 0; v < p.num_vertices(); ++v) EXPECT_LE((p.positions[v] - f.meshes[1].positions[v]).norm(), 1e-9);
  r = run_cli("blend " + f.args(5) + "--polygon 0,0 --coords mean-value -o " + f.out("c.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("5-gon, mean-value"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("five=0.2"), std::string::npos) << r.out;
  r = run_cli("blend " + f.args(3) + "--polygon 3,3 -o " + f.out("out.obj"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("outside"), std::string::npos);
  r = run_cli("blend " + f.args(3) + "--polygon 0,3 --clamp -o " + f.out("cl.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("clamped to (0, 1)"), std::string::npos) << r.out;
  EXPECT_EQ(read(f, "cl.obj").positions, f.meshes[0].positions);
  r = run_cli("blend " + f.args(4) + "--tetra 0,0,1 -o " + f.out("t.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(f, "t.obj").positions, f.meshes[0].positions);
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--tetra 0,0,0 -o " + f.out("t3.obj")).exit_code, 2);
  r = run_cli("blend " + f.args(6) + "--polyhedron 0,0,-1 -o " + f.out("h.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(f, "h.obj").positions, f.meshes[5].positions);
}

TEST(BlendCli, CsvRecordAndMask) {
  const Files f = make_files("csv");
  const fs::path csv = f.dir / "data.csv";
  std::ofstream(csv) << "city,income,size\nA,10,5\nB,30,7\nC,20,9\n";
  CliResult r =
      run_cli("blend " + f.args(3) + "--csv '" + csv.string() + "' --row 1 --columns income,size -o " + f.out("d.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("up=1 wide=0.5"), std::string::npos) << r.out;
  r = run_cli("blend " + f.args(3) + "--csv '" + csv.string() + "' --row 1 --columns income,city -o " + f.out("e.obj"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--csv '" + csv.string() + "' -o " + f.out("e.obj")).exit_code,
            2);  // needs --row

  const fs::path mask = f.dir / "mask.txt";
  std::ofstream(mask) << "# only vertex 0\n0\n";
  r = run_cli("blend " + f.args(3) + "--weights 0,1,0 --mask up='" + mask.string() + "' -o " + f.out("m.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh m = read(f, "m.obj");
  EXPECT_EQ(m.positions[0], f.meshes[1].positions[0]);
  for (int v = 1; v < m.num_vertices(); ++v) EXPECT_EQ(m.positions[v], f.meshes[0].positions[v]);
}

TEST(BlendCli, SetFileInput) {
  const Files f = make_files("set");
  const CompatibleSet set = make_compatible_set({f.meshes[0], f.meshes[1], f.meshes[2]}, {"base", "up", "wide"});
  const fs::path glb = f.dir / "set.glb";
  write_set_glb(glb, set);
  const CliResult r = run_cli("blend '" + glb.string() + "' --weights up=0.5,wide=0.5 -o " + f.out("s.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh s = read(f, "s.ply");
  for (int v = 0; v < s.num_vertices(); ++v) {
    const Vec3 expected = f.meshes[0].positions[v] + 0.5 * (f.meshes[1].positions[v] - f.meshes[0].positions[v]) +
                          0.5 * (f.meshes[2].positions[v] - f.meshes[0].positions[v]);
    EXPECT_LE((s.positions[v] - expected).norm(), 1e-5);  // the set stores float32
  }
}

TEST(BlendCli, WritesCreaseAngleNormalsUnlessTold) {
  const Files f = make_files("normals");
  const auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  // The torus's tube bends by 45 degrees an edge: at 30 every such edge is a crease, at 60 none is.
  CliResult r = run_cli("blend " + f.args(2) + "--weights 0,1 -o " + f.out("d.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string sharp = slurp(f.dir / "d.obj");
  EXPECT_GT(count(sharp, "\nvn "), f.meshes[1].num_vertices());
  EXPECT_EQ(count(sharp, "//"), 3 * f.meshes[1].num_faces());
  EXPECT_EQ(read(f, "d.obj").positions, f.meshes[1].positions);
  EXPECT_EQ(read(f, "d.obj").triangles, f.meshes[1].triangles);
  r = run_cli("blend " + f.args(2) + "--weights 0,1 --crease 60 -o " + f.out("s.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(slurp(f.dir / "s.obj"), "\nvn "), f.meshes[1].num_vertices());
  r = run_cli("blend " + f.args(2) + "--weights 0,1 -o " + f.out("d.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(f.dir / "d.ply").find("property double nx"), std::string::npos);

  r = run_cli("blend " + f.args(2) + "--weights 0,1 --no-normals -o " + f.out("n.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string plain = slurp(f.dir / "n.obj");
  EXPECT_EQ(count(plain, "\nvn "), 0);
  EXPECT_EQ(count(plain, "//"), 0);
  r = run_cli("blend " + f.args(2) + "--weights 0,1 --no-normals -o " + f.out("n.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(f.dir / "n.ply").find("property double nx"), std::string::npos);

  EXPECT_EQ(run_cli("blend " + f.args(2) + "--weights 0,1 --crease 200 -o " + f.out("x.obj")).exit_code, 2);
  EXPECT_EQ(run_cli("blend " + f.args(2) + "--weights 0,1 --crease 20 --no-normals -o " + f.out("x.obj")).exit_code, 2);
  EXPECT_FALSE(fs::exists(f.dir / "x.obj"));
}

// --method rigid is the library's RigidBlender, written as blend writes it; masks are refused.
TEST(BlendCli, RigidMethodIsTheLibrarysRotationAwareBlend) {
  const Files f = make_files("rigid", 4);
  const CliResult r = run_cli("blend " + f.args(4) + "--weights 0,0.5,0.5,0.5 --method rigid -o " + f.out("r.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(relative, base base, rigid)"), std::string::npos) << r.out;
  const CompatibleSet set = make_compatible_set(f.meshes, {"base", "up", "wide", "twist"});
  const std::vector<double> w = {0, 0.5, 0.5, 0.5};
  const TriMesh expected = blend(set, w, {.method = BlendMethod::rigid});
  WriteOptions creased;
  creased.crease_angle_deg = 30.0;  // blend's default normals
  write_mesh(f.dir / "library.obj", expected, creased);
  EXPECT_TRUE(slurp(f.dir / "library.obj") == slurp(f.dir / "r.obj"));
  const CliResult linear = run_cli("blend " + f.args(4) + "--weights 0,0.5,0.5,0.5 -o " + f.out("linear.obj"));
  ASSERT_EQ(linear.exit_code, 0) << linear.err;
  EXPECT_FALSE(slurp(f.dir / "linear.obj") == slurp(f.dir / "r.obj"));

  std::ofstream(f.dir / "mask.txt") << "0 1 2\n";
  const CliResult masked =
      run_cli("blend " + f.args(4) + "--weights 0,1,0,0 --method rigid --mask up=" + f.out("mask.txt") + " -o " +
              f.out("m.obj"));
  EXPECT_EQ(masked.exit_code, 2);
  EXPECT_NE(masked.err.find("--mask applies to --method linear"), std::string::npos) << masked.err;
  EXPECT_EQ(run_cli("blend " + f.args(2) + "--weights 0,1 --method curved -o " + f.out("c.obj")).exit_code, 2);
}

// --inbetween NAME=TARGET@W: at W the blend is NAME exactly; past it, on the way from NAME to TARGET.
// A bad in-between is a usage error.
TEST(BlendCli, InbetweensShapeTheTargetsPath) {
  const Files f = make_files("inbetween", 3);
  CliResult r = run_cli("blend " + f.args(3) + "--weights 0,0.4,0 --inbetween wide=up@0.4 -o " + f.out("at.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(f, "at.obj").positions, f.meshes[2].positions);
  r = run_cli("blend " + f.args(3) + "--weights 0,0.7,0 --inbetween wide=up@0.4 -o " + f.out("past.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh past = read(f, "past.obj");
  double worst = 0;
  for (int v = 0; v < past.num_vertices(); ++v)
    worst =
        std::max(worst, (past.positions[v] - (0.5 * f.meshes[2].positions[v] + 0.5 * f.meshes[1].positions[v])).norm());
  EXPECT_LT(worst, 1e-5);  // OBJ text precision
  for (const char* bad : {"wide=up@1", "wide=up@0", "wide=up", "nobody=up@0.5", "base=up@0.5", "up=up@0.5"})
    EXPECT_EQ(
        run_cli("blend " + f.args(3) + "--weights 0,0.5,0 --inbetween " + bad + " -o " + f.out("x.obj")).exit_code, 2)
        << bad;
  r = run_cli("blend " + f.args(3) + "--weights 0,0.5,0.2 --inbetween wide=up@0.5 -o " + f.out("y.obj"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("takes no weight of its own"), std::string::npos) << r.err;
}

TEST(BlendCli, ErrorsHaveTheirExitCodes) {
  const Files f = make_files("errors");
  EXPECT_EQ(run_cli("blend " + f.args(3) + "-o " + f.out("x.obj")).exit_code, 2);  // no weights
  const CliResult zero = run_cli("blend " + f.args(3) + "--mode average --weights 0,0,0 -o " + f.out("x.obj"));
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(zero.out.find("weights ("), std::string::npos) << zero.out;  // the error alone, no weights line
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--weights 1,2,3,4 -o " + f.out("x.obj")).exit_code, 2);
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--weights cone=1 -o " + f.out("x.obj")).exit_code, 2);
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--weights 1,0,0 --polygon 0,0 -o " + f.out("x.obj")).exit_code, 2);
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--mode sum --weights 1,0,0 -o " + f.out("x.obj")).exit_code, 2);
  EXPECT_EQ(run_cli("blend " + f.args(3) + "--base nobody --weights 1,0,0 -o " + f.out("x.obj")).exit_code, 2);
  CliResult r = run_cli("blend " + f.args(2) + "--weights 0,1 -o " + f.paths[1]);  // overwrite an input
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("refusing"), std::string::npos);
  r = run_cli("blend " + f.args(2) + "'/nonexistent/m.obj' --weights 0,1,0 -o " + f.out("x.obj"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("/nonexistent/m.obj"), std::string::npos);
  // incompatible: a different mesh
  const fs::path other = f.dir / "other.obj";
  write_mesh(other, octahedron());
  r = run_cli("blend " + f.args(2) + "'" + other.string() + "' --weights 0,1,0 -o " + f.out("x.obj"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("other.obj: not compatible"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vertices"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1);
  r = run_cli("blend " + f.args(2) + "--weights 0,1 -o " + f.out("x.unknownformat"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_FALSE(fs::exists(f.dir / "x.obj"));
}

}  // namespace
}  // namespace mm::test
