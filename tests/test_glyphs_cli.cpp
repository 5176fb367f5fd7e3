// End-to-end tests of `multimorph glyphs`: formats, determinism, a glyph equal to `render`'s
// picture, and the exit codes of bad tables and outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/shapes/shapes.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;

namespace mm::test {
namespace {

struct Dir {
  fs::path dir;
  explicit Dir(const std::string& name) : dir(mm::test::scratch_root("glyphs_cli") / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const TriMesh s = make_shape("sphere", {.resolution = 10});
    std::vector<TriMesh> meshes(3, s);
    for (Vec3& p : meshes[1].positions) p.x() *= 1.6;
    for (Vec3& p : meshes[2].positions) p.y() *= 0.5;
    write_set_glb(dir / "set.glb", make_compatible_set(meshes, {"round", "wide", "flat"}));
    // Record 0 at both minima (the base), 1 at width's maximum (the wide object), 2 at height's.
    write("data.csv", "city,width,height,lon,lat\n\"Aa, town\",2,10,0,0\nBb,6,10,100,0\nCc,2,30,0,50\n");
  }
  void write(const std::string& file, const std::string& text) const { std::ofstream(dir / file) << text; }
  [[nodiscard]] std::string operator()(const std::string& file) const { return "'" + (dir / file).string() + "'"; }
  [[nodiscard]] std::string bytes(const std::string& file) const { return slurp(dir / file); }
  [[nodiscard]] std::string glyphs(const std::string& csv = "data.csv") const {
    return "glyphs " + (*this)("set.glb") + " --csv " + (*this)(csv) + " --columns width=wide,height=flat ";
  }
};

std::string unbase64(std::string_view text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    const size_t v = digits.find(c);
    if (v == std::string::npos) break;  // '=' padding
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8) out += static_cast<char>((bits >> (count -= 8)) & 0xFF);
  }
  return out;
}

// The PNG embedded in the SVG for record `record`.
std::string glyph_png(const std::string& svg, int record) {
  const size_t g = svg.find("<g class=\"glyph\" data-record=\"" + std::to_string(record) + "\"");
  const std::string key = "base64,";
  const size_t at = svg.find(key, g);
  if (g == std::string::npos || at == std::string::npos) return "";
  const size_t end = svg.find('"', at);
  return unbase64(std::string_view(svg).substr(at + key.size(), end - at - key.size()));
}

TEST(GlyphsCli, HelpListsTheOptions) {
  const CliResult h = run_cli("glyphs --help");
  EXPECT_EQ(h.exit_code, 0);
  for (const char* o : {"--csv", "--columns", "--label", "--layout", "--sort", "--normalize", "--mode", "--size",
                        "--page", "--title", "--no-legend", "--grid-columns"})
    EXPECT_NE(h.out.find(o), std::string::npos) << o;
}

TEST(GlyphsCli, WritesPngSvgHtmlTheSameBytesEachRun) {
  const Dir d("formats");
  for (const char* out : {"a.png", "a.svg", "a.html"}) {
    CliResult r = run_cli(d.glyphs() + "--label city --size 48x40 -o " + d(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("3 glyphs of 3 objects"), std::string::npos) << r.out;
    const std::string first = d.bytes(out);
    r = run_cli(d.glyphs() + "--label city --size 48x40 -o " + d(std::string("b") + out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(first, d.bytes(std::string("b") + out)) << out;
  }
  EXPECT_EQ(d.bytes("a.png").substr(1, 3), "PNG");
  EXPECT_EQ(d.bytes("a.svg").rfind("<?xml", 0), 0u);
  EXPECT_NE(d.bytes("a.svg").find(">Aa, town</text>"), std::string::npos);  // a quoted cell
  EXPECT_NE(d.bytes("a.html").find("<title>Bb\ncity: Bb\nwidth: 6"), std::string::npos);
}

TEST(GlyphsCli, AGlyphAtAnAttributesMaximumIsRendersPicture) {
  const Dir d("render");
  CliResult r = run_cli(d.glyphs() + "--size 48x40 -o " + d("g.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Every glyph fits the wide object's box, so `render` of that blend frames it the same way.
  r = run_cli("render " + d("set.glb") + " --weights 0,1,0 --size 48x40 -o " + d("wide.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = d.bytes("g.svg");
  EXPECT_EQ(glyph_png(svg, 1), d.bytes("wide.png"));
  r = run_cli("render " + d("set.glb") + " --size 48x40 -o " + d("round.png"));  // the base alone
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(glyph_png(svg, 0), d.bytes("round.png"));  // framed on the wide box, not the base's own
  EXPECT_NE(glyph_png(svg, 0), glyph_png(svg, 1));
}

TEST(GlyphsCli, ScatterAndSortOptions) {
  const Dir d("layouts");
  CliResult r = run_cli(d.glyphs() + "--size 40x40 --layout xy:lon,lat --page 300x200 -o " + d("map.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(d.glyphs() + "--size 40x40 --sort height --normalize rank -o " + d("sorted.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(d.glyphs() + "--size 40x40 --layout xy:lon,lat --sort height -o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--sort applies to --layout grid"), std::string::npos) << r.err;
  r = run_cli(d.glyphs() + "--page 300x200 -o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli(d.glyphs() + "--layout map -o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("grid or xy:XCOL,YCOL"), std::string::npos) << r.err;
  // A dense plot area: the glyphs that still overlap are reported.
  r = run_cli(d.glyphs() + "--size 40x40 --layout xy:lon,lat --page 60x60 -o " + d("crowded.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("still overlap"), std::string::npos) << r.err;
}

TEST(GlyphsCli, BadTablesAreUsageErrorsNamingRowAndColumn) {
  const Dir d("bad");
  d.write("missing.csv", "city,width,height\nA,1,2\nB,,3\n");
  CliResult r = run_cli(d.glyphs("missing.csv") + "-o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.csv:3: record 1, column 'width': missing value"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1);
  d.write("text.csv", "city,width,height\nA,1,2\nB,3,tall\n");
  r = run_cli(d.glyphs("text.csv") + "-o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("text.csv:3: record 1, column 'height': 'tall' is not a finite number"), std::string::npos)
      << r.err;
  r = run_cli("glyphs " + d("set.glb") + " --csv " + d("data.csv") + " --columns size=wide -o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 'size'"), std::string::npos) << r.err;
  r = run_cli("glyphs " + d("set.glb") + " --csv " + d("data.csv") + " --columns width=cone -o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no object named 'cone'"), std::string::npos) << r.err;
  r = run_cli("glyphs " + d("set.glb") + " --csv " + d("data.csv") + " --columns width -o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 2);
  d.write("short.csv", "city,width,height\nA,1\n");  // a record with a cell too few: a malformed file
  r = run_cli(d.glyphs("short.csv") + "-o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("short.csv:2: 2 cells, the header has 3"), std::string::npos) << r.err;
  r = run_cli(d.glyphs("absent.csv") + "-o " + d("x.png"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_FALSE(fs::exists(d.dir / "x.png"));
}

TEST(GlyphsCli, OutputsAreCheckedBeforeAnyWork) {
  const Dir d("outputs");
  CliResult r = run_cli(d.glyphs() + "-o " + d("x.jpg"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("x.jpg: unknown picture format '.jpg' (.png, .svg or .html)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.dir / "x.jpg"));
  r = run_cli(d.glyphs() + "-o " + d("no/such/folder/x.png"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("does not exist (output)"), std::string::npos) << r.err;
  r = run_cli(d.glyphs() + "-o " + d("data.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("output is also an input"), std::string::npos) << r.err;
  r = run_cli(d.glyphs() + "-o " + d(""));
  EXPECT_EQ(r.exit_code, 3);  // a folder
}

}  // namespace
}  // namespace mm::test
