// End-to-end tests of the command-line tool: exit codes, messages, outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli_runner.h"
#include "ffmpeg_tools.h"
#include "multimorph/render/video.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;

namespace mm::test {
namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = mm::test::scratch_root("cli_test") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Cli, VersionAndHelp) {
  const CliResult v = run_cli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("multimorph"), std::string::npos);
  for (const char* sub : {"info", "shapes", "demo"}) {
    const CliResult h = run_cli(std::string(sub) + " --help");
    EXPECT_EQ(h.exit_code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("no-such-command").exit_code, 2);
  EXPECT_EQ(run_cli("info").exit_code, 2);  // missing FILE
  EXPECT_EQ(run_cli("shapes --resolution x -o /tmp").exit_code, 2);
  const CliResult r = run_cli("shapes no_such_shape -o " + scratch("usage").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_shape"), std::string::npos);
}

TEST(Cli, MissingFileExitsThreeWithOneLineNamingIt) {
  const CliResult r = run_cli("info /nonexistent/cow.off");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/cow.off"), std::string::npos);
}

// Every file of Assimp's invalid/ folder: a documented code, one line naming the file, no crash.
TEST(Cli, AssimpInvalidModelsGiveCleanErrors) {
  const fs::path dir = fs::path(MM_ASSIMP_MODELS_DIR) / "invalid";
  if (!fs::exists(dir)) GTEST_SKIP() << "assimp-testmodels not installed";
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".txt") continue;
    const CliResult r = run_cli("info --check '" + entry.path().string() + "'");
    EXPECT_TRUE(r.exit_code == 3 || r.exit_code == 4) << entry.path() << " exit " << r.exit_code << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << entry.path() << ": " << r.err;
    EXPECT_NE(r.err.find(entry.path().filename().string()), std::string::npos) << r.err;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// Fuzzer findings that crashed Assimp or took it to 12-19 GB: one line naming the file, exit 3,
// within the default budget (1 GB for these sizes).
TEST(Cli, FuzzerFindingsExitThreeWithOneLine) {
  const fs::path dir = fs::path(MM_TEST_DATA_DIR) / "fuzz";
  for (const auto& [name, problem] : {std::pair{"assimp-ase-segfault.ase", "line 26: unbalanced '}'"},
                                      std::pair{"assimp-dae-19gb.dae", "the importer needed more than 1 GB"},
                                      std::pair{"assimp-q3o-12gb.q3o", "the importer needed more than 1 GB"}}) {
    const std::string file = (dir / name).string();
    const CliResult r = run_cli("info '" + file + "'");
    EXPECT_EQ(r.exit_code, 3) << name << ": " << r.err;
    EXPECT_EQ(r.err, "multimorph: " + file + ": " + problem + "\n");
  }
}

TEST(Cli, ImporterBudgetOptions) {
  const std::string dir = std::string(MM_TEST_DATA_DIR) + "/fuzz/";
  const CliResult memory = run_cli("info --importer-memory 0.5 '" + dir + "assimp-q3o-12gb.q3o'");
  EXPECT_EQ(memory.exit_code, 3);
  EXPECT_NE(memory.err.find("assimp-q3o-12gb.q3o: the importer needed more than 0.5 GB"), std::string::npos)
      << memory.err;
  // 1 GB takes this file about a second: the clock ends it first.
  const CliResult time = run_cli("info --importer-time 0.2 --importer-memory 1 '" + dir + "assimp-dae-19gb.dae'");
  EXPECT_EQ(time.exit_code, 3);
  EXPECT_NE(time.err.find("assimp-dae-19gb.dae: the importer took more than 0.2 s"), std::string::npos) << time.err;
  EXPECT_EQ(run_cli("info --importer-memory 0 x.dae").exit_code, 2);
  EXPECT_EQ(run_cli("info --importer-time -1 x.dae").exit_code, 2);
  // A valid model still loads through the child process.
  const CliResult duck = run_cli("info --importer-memory 2 --importer-time 60 '" + std::string(MM_ASSIMP_MODELS_DIR) +
                                 "/Collada/duck.dae'");
  EXPECT_EQ(duck.exit_code, 0) << duck.err;
  EXPECT_NE(duck.out.find("vertices"), std::string::npos);
  // Every command that reads mesh files has them.
  for (const char* command : {"info", "param", "compat", "distance", "blend", "render", "view"}) {
    const CliResult help = run_cli(std::string(command) + " --help");
    EXPECT_NE(help.out.find("--importer-memory"), std::string::npos) << command;
    EXPECT_NE(help.out.find("--importer-time"), std::string::npos) << command;
  }
}

TEST(Cli, ShapesAreWrittenAndUsable) {
  const fs::path dir = scratch("shapes");
  const CliResult r = run_cli("shapes sphere cube torus --resolution 8 -o '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"sphere", "cube", "torus"}) EXPECT_TRUE(fs::exists(dir / (std::string(name) + ".obj")));

  const CliResult ok =
      run_cli("info --check '" + (dir / "sphere.obj").string() + "' '" + (dir / "cube.obj").string() + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("verdict: usable for morphing"), std::string::npos);

  const CliResult torus = run_cli("info --check '" + (dir / "torus.obj").string() + "'");
  EXPECT_EQ(torus.exit_code, 4);
  EXPECT_NE(torus.out.find("genus 1: a spherical map needs genus 0"), std::string::npos);
}

TEST(Cli, InfoJsonDescribesTheMesh) {
  const fs::path dir = scratch("json");
  ASSERT_EQ(run_cli("shapes cube -r 4 -o '" + dir.string() + "'").exit_code, 0);
  const CliResult r = run_cli("info --json '" + (dir / "cube.obj").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_TRUE(j[0]["usable"].get<bool>());
  EXPECT_EQ(j[0]["genus"].get<int>(), 0);
  EXPECT_EQ(j[0]["components"].get<int>(), 1);
  EXPECT_GT(j[0]["volume"].get<double>(), 0.0);
}

// The files the demo's summary announces ("  wrote PATH (what)"; a PATH ending in / is a
// directory "(N files: ...)"): each must exist, each directory hold N files.
std::vector<std::string> check_announced_files(const std::string& out) {
  std::vector<std::string> files;
  std::istringstream lines(out.substr(out.find("\nsummary")));
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  wrote ", 0) != 0) continue;
    const size_t paren = line.find(" (");
    const std::string path = line.substr(8, paren - 8);
    files.push_back(path);
    if (path.back() == '/') {
      EXPECT_TRUE(fs::is_directory(path)) << path;
      int n = 0;
      for (const auto& e : fs::directory_iterator(path)) n += e.is_regular_file();
      EXPECT_EQ(std::to_string(n), line.substr(paren + 2, line.find(" files", paren) - paren - 2)) << line;
    } else {
      EXPECT_TRUE(fs::is_regular_file(path) && fs::file_size(path) > 0) << path;
    }
  }
  return files;
}

bool announced(const std::vector<std::string>& files, const std::string& end) {
  return std::any_of(files.begin(), files.end(), [&](const std::string& f) { return f.ends_with(end); });
}

TEST(Cli, DemoRunsThePipelineAndWritesWhatItAnnounces) {
  const fs::path dir = scratch("demo");
  const CliResult r = run_cli("demo -r 8 -o '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("all shapes as expected"), std::string::npos) << r.out;
  const std::vector<std::string> files = check_announced_files(r.out);
  for (const char* end : {"shapes/", "maps/", "compat/cgc/", "compat/mbw/", "blends/cgc_25_25_50.obj",
                          "blends/cgc_25_25_50.png", "blends/cgc_100_100_100.png", "blends/mbw_centre.obj",
                          "mbw_sheet.png", "animation/cgc.glb", "animation/keys.json", "remesh_study.png"})
    EXPECT_TRUE(announced(files, end)) << end << "\n" << r.out;
  if (mm::find_program("ffmpeg")) {
    EXPECT_TRUE(announced(files, "animation/cgc.mp4")) << r.out;
    EXPECT_EQ(probed_frames(dir / "animation" / "cgc.mp4"), 91);  // 3 s at 30 fps, both ends
  }
  for (const char* quality : {"Hausdorff", "RMS", "done in"})
    EXPECT_NE(r.out.find(quality), std::string::npos) << quality;
  EXPECT_TRUE(fs::exists(dir / "shapes" / "torus.obj"));
  EXPECT_FALSE(fs::exists(dir / "maps" / "torus.obj"));

  // The remesh study pictures what compat writes: the same shape on the same grid, byte for byte
  // (--align world: each map on its own, as the study makes it for one shape).
  const fs::path compat = dir / "study_by_compat";
  const CliResult c =
      run_cli("compat '" + (dir / "shapes" / "bowling_pin.obj").string() + "' '" +
              (dir / "shapes" / "hose.obj").string() + "' -g ico:4 --align world -o '" + compat.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (const char* name : {"bowling_pin", "hose"})
    EXPECT_EQ(slurp(compat / (std::string(name) + ".obj")),
              slurp(dir / "remesh_study" / (std::string(name) + "-ico4.obj")))
        << name;
}

TEST(Cli, DemoWithoutFfmpegSkipsOnlyTheVideo) {
  const fs::path dir = scratch("demo_no_ffmpeg");
  const ScopedPath path((dir / "empty").string());
  const CliResult r = run_cli("demo -r 8 -o '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("video skipped: ffmpeg not found"), std::string::npos) << r.out;
  const std::vector<std::string> files = check_announced_files(r.out);
  EXPECT_FALSE(announced(files, ".mp4"));
  EXPECT_TRUE(announced(files, "animation/cgc.glb"));
  EXPECT_TRUE(announced(files, "remesh_study.png"));
  EXPECT_FALSE(fs::exists(dir / "animation" / "cgc.mp4"));
}

// CGAL's data meshes: `info` never crashes, and the known closed genus-0 ones are usable.
constexpr const char* KNOWN_CGAL_GENUS0[] = {"armadillo",  "bear",        "bull",       "bunny00", "camel",
                                             "cow",        "dino",        "diplodocus", "hand",    "homer",
                                             "man",        "triceratops", "fandisk",    "sphere",  "cube",
                                             "octahedron", "tetrahedron", "ellipsoid",  "cactus",  "blobby"};
TEST(Cli, InfoOverAllCgalDataMeshes) {
  const fs::path dir = MM_CGAL_DATA_DIR;
  if (!fs::exists(dir)) GTEST_SKIP() << "libcgal-demo data not extracted";
  std::string args = "info --json";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".off") {
      args += " '" + entry.path().string() + "'";
      ++files;
    }
  const CliResult r = run_cli(args);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << "exit " << r.exit_code << "\n" << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(static_cast<int>(j.size()), files);
  std::set<std::string> usable;
  for (const auto& m : j)
    if (m.value("usable", false)) usable.insert(fs::path(m["file"].get<std::string>()).stem().string());
  for (const char* known : KNOWN_CGAL_GENUS0)
    EXPECT_TRUE(usable.count(known)) << known << " should be usable for morphing";
}

}  // namespace
}  // namespace mm::test

namespace mm::test {
namespace {

// Hand-written OFF files for each kind of bad mesh: `info --check` and `param` name the file and
// the problem in one line, with the documented exit code.
TEST(Cli, BadMeshesGetTheirExitCodes) {
  const fs::path dir = scratch("bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return "'" + (dir / name).string() + "'";
  };
  const std::string octa_v = "1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n";
  const std::string octa_f = "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  struct Case {
    std::string file, text, message;
    int code;
  };
  const std::vector<Case> cases = {
      {"nan.off", "OFF\n6 8 0\nnan 0 0\n" + octa_v.substr(6) + octa_f, "NaN", 4},
      {"inf.off", "OFF\n6 8 0\ninf 0 0\n" + octa_v.substr(6) + octa_f, "NaN or infinite", 4},
      {"open.off", "OFF\n6 7 0\n" + octa_v + octa_f.substr(0, octa_f.rfind("3 0 3 5")), "open: 1 boundary loop", 4},
      {"index.off", "OFF\n6 8 0\n" + octa_v + "3 0 2 9\n" + octa_f.substr(8), "vertex", 3},
      {"two.off",
       "OFF\n12 16 0\n" + octa_v + "11 0 0\n9 0 0\n10 1 0\n10 -1 0\n10 0 1\n10 0 -1\n" + octa_f +
           "3 6 8 10\n3 8 7 10\n3 7 9 10\n3 9 6 10\n3 8 6 11\n3 7 8 11\n3 9 7 11\n3 6 9 11\n",
       "2 connected components", 4},
      {"fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n", "non-manifold", 4},
      {"empty.off", "", "empty", 3},
      {"garbage.off", "OFF\n3 1 0\n0 0 zero\n", "", 3},
  };
  for (const Case& c : cases) {
    const std::string path = write(c.file, c.text);
    for (const std::string& cmd :
         {"info --check " + path, "param " + path + " -o '" + (dir / "map.obj").string() + "'"}) {
      const CliResult r = run_cli(cmd);
      EXPECT_EQ(r.exit_code, c.code) << cmd << ": " << r.err << r.out;
      EXPECT_NE((r.err + r.out).find(c.message), std::string::npos) << cmd << ": " << r.err << r.out;
      if (cmd.rfind("param", 0) == 0) {
        EXPECT_EQ(count_lines(r.err), 1) << cmd << ": " << r.err;
        EXPECT_NE(r.err.find(c.file), std::string::npos) << r.err;
      }
    }
    EXPECT_FALSE(fs::exists(dir / "map.obj")) << c.file;
  }
  // A torus (genus 1) from the built-in shapes.
  ASSERT_EQ(run_cli("shapes torus -r 8 -o '" + dir.string() + "'").exit_code, 0);
  const CliResult t = run_cli("param '" + (dir / "torus.obj").string() + "' -o '" + (dir / "map.obj").string() + "'");
  EXPECT_EQ(t.exit_code, 4);
  EXPECT_NE(t.err.find("genus 1: a spherical map needs genus 0"), std::string::npos);
}

}  // namespace
}  // namespace mm::test
