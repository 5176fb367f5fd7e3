// End-to-end tests of `param`, `compat` and `distance`.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/param/sphere_map.h"
#include "scratch_dir.h"
#include "support/ground_truth.h"

namespace fs = std::filesystem;

namespace mm::test {
namespace {

class CompatCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = mm::test::scratch_root("compat_cli");
    fs::remove_all(dir_);
    ASSERT_EQ(
        run_cli("shapes sphere cube cone capsule torus letter_g -r 10 -o '" + (dir_ / "in").string() + "'").exit_code,
        0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string in(const std::string& name) { return "'" + (dir_ / "in" / (name + ".obj")).string() + "'"; }
  static fs::path dir_;
};
fs::path CompatCli::dir_;

TEST_F(CompatCli, ParamWritesABijectiveMapWithReport) {
  const fs::path out = dir_ / "cone_map.ply", report = dir_ / "cone_map.json";
  const CliResult r = run_cli("param " + in("cone") + " -o '" + out.string() + "' --report '" + report.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriMesh input = read_mesh(dir_ / "in" / "cone.obj");
  const TriMesh map = read_mesh(out);
  ASSERT_EQ(map.num_vertices(), input.num_vertices());
  EXPECT_EQ(map.triangles, input.triangles);
  EXPECT_TRUE(check_sphere_map(map.triangles, map.positions).bijective());
  const auto j = nlohmann::json::parse(slurp(report));
  EXPECT_GE(j["mean_log_area_ratio"].get<double>(), 0.0);
  // A higher angle weight trades equal areas for angles.
  const fs::path conformal_report = dir_ / "cone_map_10.json";
  ASSERT_EQ(run_cli("param " + in("cone") + " --angle-weight 10 -o '" + (dir_ / "cone_map_10.ply").string() +
                    "' --report '" + conformal_report.string() + "'")
                .exit_code,
            0);
  const auto k = nlohmann::json::parse(slurp(conformal_report));
  EXPECT_GT(k["mean_log_area_ratio"].get<double>(), j["mean_log_area_ratio"].get<double>());
  EXPECT_LT(k["mean_quasi_conformal"].get<double>(), j["mean_quasi_conformal"].get<double>());
}

TEST_F(CompatCli, ParamRefusesTheTorusAndOverwritingItsInput) {
  const CliResult torus = run_cli("param " + in("torus") + " -o '" + (dir_ / "t.obj").string() + "'");
  EXPECT_EQ(torus.exit_code, 4);
  EXPECT_EQ(count_lines(torus.err), 1) << torus.err;
  EXPECT_NE(torus.err.find("torus.obj: genus 1"), std::string::npos) << torus.err;
  EXPECT_EQ(run_cli("param " + in("cone") + " -o " + in("cone")).exit_code, 2);
}

// view makes plain meshes compatible with compat's options and code: a bad input or option is
// refused by both alike (same one-line message, same exit code), before any server starts.
TEST_F(CompatCli, ViewRefusesWhatCompatRefuses) {
  const std::string out = " -o '" + (dir_ / "refused").string() + "'";
  for (const std::string& args :
       {in("cube") + " " + in("torus"), in("cube") + " " + in("sphere") + " --simplify 50",
        in("cube") + " " + in("sphere") + " -g bogus:3", in("cube") + " '" + (dir_ / "missing.obj").string() + "'"}) {
    const CliResult compat = run_cli("compat " + args + out);
    const CliResult view = run_cli("view " + args);
    EXPECT_NE(compat.exit_code, 0) << args;
    EXPECT_EQ(view.exit_code, compat.exit_code) << args << ": " << view.err;
    EXPECT_EQ(view.err, compat.err) << args;
    EXPECT_EQ(count_lines(view.err), 1) << view.err;
  }
  EXPECT_EQ(run_cli("view " + in("cube") + " --grid ico:2").exit_code, 2);  // one mesh: compat needs two
}

TEST_F(CompatCli, OverlayReproducesEveryInputAndSimplifies) {
  const fs::path out = dir_ / "overlay";
  const CliResult r = run_cli("compat " + in("cube") + " " + in("cone") + " " + in("capsule") +
                              " --method overlay -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(j["method"], "overlay");
  EXPECT_EQ(j["schedule"], "direct");
  EXPECT_EQ(j["passes"].size(), 1u);
  for (const auto& input : j["inputs"]) EXPECT_LT(input["hausdorff_percent"].get<double>(), 1e-7) << input["name"];
  const CompatibleSet set = read_set_glb(out / "set.glb");
  EXPECT_EQ(set.num_objects(), 3);
  EXPECT_EQ(read_mesh(out / "cone.obj").triangles, read_mesh(out / "cube.obj").triangles);

  // The thesis's schedule: two passes for three inputs (one carried), the same supermesh.
  const fs::path pairwise = dir_ / "overlay_pairwise";
  const CliResult p = run_cli("compat " + in("cube") + " " + in("cone") + " " + in("capsule") +
                              " --method overlay --schedule pairwise --no-measure -o '" + pairwise.string() + "'");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto jp = nlohmann::json::parse(slurp(pairwise / "report.json"));
  EXPECT_EQ(jp["passes"].size(), 2u);
  EXPECT_EQ(jp["passes"][1]["supermesh_vertices"], j["passes"][0]["supermesh_vertices"]);
  EXPECT_EQ(jp["vertices"], j["vertices"]);
  EXPECT_EQ(read_mesh(pairwise / "cone.obj").triangles, read_mesh(out / "cone.obj").triangles);

  const fs::path small = dir_ / "overlay_small";
  const CliResult s = run_cli("compat " + in("cube") + " " + in("cone") + " --method overlay --simplify 300 -o '" +
                              small.string() + "'");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_LE(read_mesh(small / "cube.obj").num_vertices(), 301);
  EXPECT_EQ(
      run_cli("compat " + in("cube") + " " + in("cone") + " --simplify 300 -o '" + small.string() + "'").exit_code, 2);
}

TEST_F(CompatCli, CompatWritesOneConnectivityForAll) {
  const fs::path out = dir_ / "set";
  const CliResult r = run_cli("compat " + in("sphere") + " " + in("cube") + " " + in("capsule") + " --grid ico:4 -o '" +
                              out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<TriMesh> meshes;
  for (const char* n : {"sphere", "cube", "capsule"}) meshes.push_back(read_mesh(out / (std::string(n) + ".obj")));
  for (const TriMesh& m : meshes) {
    EXPECT_EQ(m.num_vertices(), 10 * 256 + 2);
    EXPECT_EQ(m.triangles, meshes[0].triangles);
    const MeshReport rep = analyze(m);
    EXPECT_TRUE(rep.morphable());
    EXPECT_EQ(rep.degenerate_faces, 0);
  }
  const CompatibleSet set = read_set_glb(out / "set.glb");
  EXPECT_EQ(set.names, (std::vector<std::string>{"sphere", "cube", "capsule"}));
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(report["inputs"].size(), 3u);
  EXPECT_EQ(report["angle_weight"].get<double>(), 0.1);  // a uniform grid: equal areas
  for (const auto& in : report["inputs"]) {
    EXPECT_LT(in["hausdorff_percent"].get<double>(), 3.0) << in["name"];
    EXPECT_GT(in["hausdorff_percent"].get<double>(), 0.0) << in["name"];
  }
  // Inputs keep their own coordinates: the cube's remesh spans the cube's box.
  const BoundingBox box = bounding_box(meshes[1]), original = bounding_box(read_mesh(dir_ / "in" / "cube.obj"));
  EXPECT_NEAR((box.min - original.min).norm(), 0.0, 1e-9);
  EXPECT_NEAR((box.max - original.max).norm(), 0.0, 1e-9);
}

// --angle-weight, --no-fold-repair and --crease-angle reach the library; the report says what was used and done.
TEST_F(CompatCli, AngleWeightAndFoldRepairOptions) {
  const fs::path plain = dir_ / "plain", repaired = dir_ / "repaired";
  const std::string inputs = "compat " + in("cone") + " " + in("capsule") + " --grid ico:4 --angle-weight 0.02";
  ASSERT_EQ(run_cli(inputs + " --no-fold-repair -o '" + plain.string() + "'").exit_code, 0);
  ASSERT_EQ(run_cli(inputs + " -o '" + repaired.string() + "'").exit_code, 0);
  const auto a = nlohmann::json::parse(slurp(plain / "report.json"));
  const auto b = nlohmann::json::parse(slurp(repaired / "report.json"));
  EXPECT_EQ(a["angle_weight"].get<double>(), 0.02);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a["inputs"][i]["fold_repair"]["moves"].get<int>(), 0);
    EXPECT_EQ(a["inputs"][i]["fold_repair"]["folded_before"].get<int>(), 0);
    EXPECT_LE(b["inputs"][i]["folded_faces"].get<int>(), a["inputs"][i]["folded_faces"].get<int>());
    EXPECT_EQ(b["inputs"][i]["fold_repair"]["folded_before"].get<int>(), a["inputs"][i]["folded_faces"].get<int>());
  }
  EXPECT_GT(b["inputs"][0]["creases"]["vertices"].get<int>(), 0);  // the cone's rim
  const fs::path smooth = dir_ / "no_creases";
  ASSERT_EQ(run_cli(inputs + " --crease-angle 0 -o '" + smooth.string() + "'").exit_code, 0);
  const auto c = nlohmann::json::parse(slurp(smooth / "report.json"));
  EXPECT_EQ(c["inputs"][0]["creases"]["vertices"].get<int>(), 0);
  EXPECT_GT(c["inputs"][0]["hausdorff_percent"].get<double>(), b["inputs"][0]["hausdorff_percent"].get<double>());
  const CliResult zero =
      run_cli("compat " + in("cone") + " " + in("capsule") + " --angle-weight 0 -o '" + (dir_ / "zero").string() + "'");
  EXPECT_EQ(zero.exit_code, 2);  // a usage error: the message, then the command's help
  EXPECT_NE(zero.err.find("--angle-weight: Value 0 not in range 0.001"), std::string::npos) << zero.err;
}

TEST_F(CompatCli, CompatErrors) {
  const std::string out = " -o '" + (dir_ / "bad").string() + "'";
  EXPECT_EQ(run_cli("compat " + in("sphere") + out).exit_code, 2);  // one input
  const CliResult torus = run_cli("compat " + in("sphere") + " " + in("torus") + out);
  EXPECT_EQ(torus.exit_code, 4);
  EXPECT_NE(torus.err.find("torus.obj: genus 1"), std::string::npos);
  EXPECT_EQ(run_cli("compat " + in("sphere") + " " + in("cube") + " --grid hex:3" + out).exit_code, 2);
  EXPECT_EQ(run_cli("compat " + in("sphere") + " /nonexistent.off" + out).exit_code, 3);
  const CliResult large =
      run_cli("compat " + in("sphere") + " " + in("cube") + " -m overlay --max-supermesh 100" + out);
  EXPECT_EQ(large.exit_code, 2);
  EXPECT_NE(large.err.find("more than the limit of 100 (--max-supermesh raises it"), std::string::npos) << large.err;
  EXPECT_EQ(run_cli("compat " + in("sphere") + " " + in("cube") + " --max-supermesh 100" + out).exit_code, 2);
  // An output folder that cannot be one fails before any work, exit 3, naming the path.
  std::ofstream(dir_ / "afile") << "x";
  for (const std::string o : {"afile", "afile/sub"}) {
    const CliResult r = run_cli("compat " + in("sphere") + " " + in("cube") + " -o '" + (dir_ / o).string() + "'");
    EXPECT_EQ(r.exit_code, 3) << o;
    EXPECT_NE(r.err.find("(output folder)"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << o;  // nothing computed
  }
  // A triangle soup: refused with the advice to weld, accepted with --weld.
  {
    const TriMesh cube = read_mesh(dir_ / "in" / "cube.obj");
    TriMesh soup;
    for (const Tri& t : cube.triangles) {
      const int n = soup.num_vertices();
      for (int v : t) soup.positions.push_back(cube.positions[v]);
      soup.triangles.push_back({n, n + 1, n + 2});
    }
    write_mesh(dir_ / "in" / "soup.obj", soup);
    const CliResult refused = run_cli("compat " + in("soup") + " " + in("sphere") + out);
    EXPECT_EQ(refused.exit_code, 4);
    EXPECT_NE(refused.err.find("soup.obj: open:"), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find("--weld 0"), std::string::npos) << refused.err;
    const CliResult welded = run_cli("compat " + in("soup") + " " + in("sphere") + " --weld 0 -g ico:2 -o '" +
                                     (dir_ / "soup").string() + "'");
    EXPECT_EQ(welded.exit_code, 0) << welded.err;
  }
  const CliResult nodir =
      run_cli("param " + in("sphere") + " -o '" + (dir_ / "no" / "such" / "map.obj").string() + "'");
  EXPECT_EQ(nodir.exit_code, 3);
  EXPECT_NE(nodir.err.find("does not exist (output)"), std::string::npos) << nodir.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "set.glb"));
}

TEST_F(CompatCli, DistanceOfAMeshToItselfIsZero) {
  const CliResult r = run_cli("distance " + in("cube") + " " + in("cube") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(nlohmann::json::parse(r.out)["hausdorff"].get<double>(), 1e-12);
  const CliResult s = run_cli("distance " + in("cube") + " " + in("sphere"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("Hausdorff"), std::string::npos);
}

// The tool is a thin client: the same files through `compat` and through make_compatible give the
// same bytes, an inward-facing file included (the library flips it; the tool says so).
TEST_F(CompatCli, TheToolWritesWhatTheLibraryMakes) {
  TriMesh inward = read_mesh(dir_ / "in" / "cone.obj");
  for (Tri& t : inward.triangles) std::swap(t[1], t[2]);
  write_mesh(dir_ / "in" / "inward_cone.obj", inward);
  const fs::path out = dir_ / "same";
  const CliResult r =
      run_cli("compat " + in("capsule") + " " + in("inward_cone") + " -g ico:3 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("inward_cone.obj: faces re-oriented to point outward"), std::string::npos) << r.err;
  CompatOptions options;
  options.method = RemeshOptions{.grid = parse_grid_spec("ico:3")};
  const CompatResult made =
      make_compatible({read_mesh(dir_ / "in" / "capsule.obj"), read_mesh(dir_ / "in" / "inward_cone.obj")},
                      {"capsule", "inward_cone"}, options);
  EXPECT_TRUE(made.report.inputs[1].reoriented);
  const fs::path lib = dir_ / "same_library";
  fs::create_directories(lib);
  for (int i = 0; i < 2; ++i) {
    write_mesh(lib / (made.set.names[i] + ".obj"), made.set.mesh(i));
    EXPECT_EQ(slurp(lib / (made.set.names[i] + ".obj")), slurp(out / (made.set.names[i] + ".obj")))
        << made.set.names[i];
  }
  write_set_glb(lib / "set.glb", made.set);
  EXPECT_EQ(slurp(lib / "set.glb"), slurp(out / "set.glb"));
}

// --register rigid writes a turned copy in the first input's frame; without it compat notes the
// turn and names the option. Options of the other method are refused.
// Eight landmarks through the tool: each is the vertex of every output that report.json names, exactly
// on the landmark of its input; a landmark file that misses an input is refused before any work.
TEST_F(CompatCli, LandmarksAreOutputVerticesExactlyOnThem) {
  const fs::path fine = dir_ / "fine";
  ASSERT_EQ(run_cli("shapes capsule -r 15 -o '" + fine.string() + "'").exit_code, 0);
  const TriMesh a = read_mesh(dir_ / "in" / "capsule.obj"), b = read_mesh(fine / "capsule.obj");
  const std::vector<int> la = truth::farthest_point_samples(a, 8);  // and b's vertices nearest to them
  std::vector<int> lb;
  for (int v : la) lb.push_back(truth::nearest_vertex(b, a.positions[v]));
  const fs::path marks = dir_ / "marks.json", out = dir_ / "landmarked";
  std::ofstream(marks) << nlohmann::json({la, lb}).dump();
  const CliResult r = run_cli("compat " + in("capsule") + " '" + (fine / "capsule.obj").string() +
                              "' -g ico:3 --landmarks '" + marks.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "report.json"));
  const std::vector<int> outputs = j["landmark_outputs"];
  ASSERT_EQ(outputs.size(), 8u);
  const TriMesh outs[] = {read_mesh(out / "capsule.obj"), read_mesh(out / "capsule-2.obj")};
  const TriMesh* ins[] = {&a, &b};
  const std::vector<int>* lists[] = {&la, &lb};
  for (int i = 0; i < 2; ++i) {
    const double diagonal = bounding_box(*ins[i]).diagonal();
    for (size_t k = 0; k < outputs.size(); ++k)
      EXPECT_LE((outs[i].positions[outputs[k]] - ins[i]->positions[(*lists[i])[k]]).norm(), 1e-9 * diagonal) << i << k;
    EXPECT_LE(j["inputs"][i]["landmark_error_percent"].get<double>(), 1e-7);
  }
  EXPECT_EQ(r.err.find("sizes differ"), std::string::npos) << r.err;  // one size
  std::ofstream(marks) << R"({"capsule": [0], "nobody": [1]})";
  const CliResult bad = run_cli("compat " + in("capsule") + " " + in("cone") + " --landmarks '" + marks.string() +
                                "' -o '" + (dir_ / "bad_marks").string() + "'");
  EXPECT_EQ(bad.exit_code, 3) << bad.err;  // a malformed input file
  EXPECT_NE(bad.err.find("no landmarks for 'cone'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad_marks"));
}

// Inputs of very different sizes: compat says so on stderr, naming the options that help, and in
// report.json.
TEST_F(CompatCli, VeryDifferentSizesAreNoted) {
  TriMesh tiny = read_mesh(dir_ / "in" / "cube.obj");
  for (Vec3& p : tiny.positions) p *= 0.05;
  write_mesh(dir_ / "tiny.obj", tiny);
  const fs::path out = dir_ / "sizes";
  const CliResult r =
      run_cli("compat " + in("sphere") + " '" + (dir_ / "tiny.obj").string() + "' -g ico:2 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("sizes differ"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--normalize"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--frame common"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_NE(j["size_warning"].get<std::string>().find("tiny (diagonal"), std::string::npos);
}

// A rerun into the same folder replaces the previous run's outputs (report.json lists the files it
// wrote) and leaves everything else there alone.
TEST_F(CompatCli, ARerunIntoTheSameFolderLeavesNoOldMeshes) {
  const fs::path out = dir_ / "rerun";
  ASSERT_EQ(
      run_cli("compat " + in("sphere") + " " + in("cube") + " " + in("cone") + " -g ico:2 -o '" + out.string() + "'")
          .exit_code,
      0);
  ASSERT_TRUE(fs::exists(out / "cone.obj"));
  std::ofstream(out / "notes.txt") << "mine";
  const CliResult r = run_cli("compat " + in("sphere") + " " + in("capsule") + " -g ico:2 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "cone.obj"));
  EXPECT_FALSE(fs::exists(out / "cube.obj"));
  EXPECT_TRUE(fs::exists(out / "capsule.obj"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  const auto j = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(j["files"], nlohmann::json({"sphere.obj", "capsule.obj", "set.glb", "report.json"}));
}

TEST_F(CompatCli, RegisterAndMethodOptions) {
  TriMesh turned = read_mesh(dir_ / "in" / "letter_g.obj");  // no symmetry: one right orientation
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(2.0, Vec3(1, 0.2, 0).normalized()).toRotationMatrix();
  for (Vec3& p : turned.positions) p = rot * p + Vec3(1, 2, 3);
  write_mesh(dir_ / "in" / "turned_g.obj", turned);
  // Creases off: each input decides its own, and a borderline one can go either way (README).
  const std::string inputs = in("letter_g") + " " + in("turned_g") + " -g ico:3 --crease-angle 0 --no-measure";
  const CliResult own = run_cli("compat " + inputs + " -o '" + (dir_ / "own").string() + "'");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_NE(own.err.find("--register rigid"), std::string::npos) << own.err;
  const CliResult rigid = run_cli("compat " + inputs + " --register rigid -o '" + (dir_ / "rigid").string() + "'");
  ASSERT_EQ(rigid.exit_code, 0) << rigid.err;
  EXPECT_EQ(rigid.err.find("--register"), std::string::npos) << rigid.err;
  const TriMesh a = read_mesh(dir_ / "rigid" / "letter_g.obj"), b = read_mesh(dir_ / "rigid" / "turned_g.obj");
  double worst = 0;
  for (int v = 0; v < a.num_vertices(); ++v) worst = std::max(worst, (a.positions[v] - b.positions[v]).norm());
  EXPECT_LT(worst, 0.002 * bounding_box(a).diagonal()) << rigid.out << rigid.err;
  const auto j = nlohmann::json::parse(slurp(dir_ / "rigid" / "report.json"));
  EXPECT_NEAR(j["inputs"][1]["registration"]["orientation_deg"].get<double>(), 2.0 * 180 / 3.14159265358979, 5.0);
  // Its map began as its targets, untangled where they fold; the summary says so.
  EXPECT_TRUE(j["inputs"][1]["registration"]["warped"].get<bool>());
  EXPECT_TRUE(j["inputs"][1]["registration"]["map_untangled"].get<bool>());
  EXPECT_NE(rigid.out.find("warped (targets untangled)"), std::string::npos) << rigid.out;
  // Method A's moves through the correspondence: the registered input follows the reference, the
  // reference meets it where it stuck.
  const int ref = j["inputs"][0]["registration"]["reference"].get<bool>() ? 0 : 1;
  EXPECT_GT(j["inputs"][1 - ref]["follow_reference"]["matched"].get<int>(), 0);
  EXPECT_EQ(j["inputs"][1 - ref]["meet_stuck"]["matched"].get<int>(), 0);
  EXPECT_LE(j["inputs"][ref]["meet_stuck"]["reached"].get<int>(), j["inputs"][ref]["meet_stuck"]["matched"].get<int>());
  for (const std::string& bad : {"--method overlay -g ico:3", "--method overlay --crease-angle 10",
                                 "--schedule pairwise", "--register sideways", "--align upright"}) {
    const CliResult r =
        run_cli("compat " + in("cone") + " " + in("capsule") + " " + bad + " -o '" + (dir_ / "bad").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << bad << ": " << r.err;
  }
}

}  // namespace
}  // namespace mm::test
