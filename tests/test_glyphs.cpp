// Glyphs: a table drawn as blended shapes (render/glyphs.h).
#include <gtest/gtest.h>

#include <string>

#include "multimorph/blend/blend.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/csv.h"
#include "multimorph/render/glyphs.h"
#include "multimorph/render/render.h"
#include "multimorph/shapes/shapes.h"

namespace mm {
namespace {

// A sphere (the neutral base), the sphere widened along x and the sphere flattened along y.
const CompatibleSet& shape_set() {
  static const CompatibleSet set = [] {
    const TriMesh s = make_shape("sphere", {.resolution = 10});
    std::vector<TriMesh> meshes(3, s);
    for (Vec3& p : meshes[1].positions) p.x() *= 1.6;
    for (Vec3& p : meshes[2].positions) p.y() *= 0.5;
    return make_compatible_set(meshes, {"round", "wide", "flat"});
  }();
  return set;
}

// Record 0 at both minima (the base), 1 at width's maximum, 2 at height's, 3 at both.
DataTable city_table() {
  return parse_csv("city,width,height,lon,lat\nA,2,10,0,0\nB,6,10,100,0\nC,2,30,0,50\nD,6,30,100,50\n", "cities.csv");
}

GlyphOptions small_glyphs() {
  GlyphOptions o;
  o.attributes = {{"width", "wide"}, {"height", "flat"}};
  o.tile = {.width = 48, .height = 40};
  o.label_column = "city";
  o.batch = 3;  // several batches
  return o;
}

// The picture's pixels at (x, y) of `page` equal `picture`'s.
::testing::AssertionResult tile_equals(const Image& page, int x, int y, const Image& picture) {
  long differ = 0;
  for (int j = 0; j < picture.height; ++j)
    for (int i = 0; i < picture.width; ++i) differ += page.at(x + i, y + j) == picture.at(i, j) ? 0 : 1;
  if (differ == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << differ << " pixels differ";
}

TEST(GlyphAttributes, ParseColumnObjectPairs) {
  const auto a = parse_glyph_attributes("income = cube, age=G");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].column, "income");
  EXPECT_EQ(a[0].object, "cube");
  EXPECT_EQ(a[1].column, "age");
  EXPECT_EQ(a[1].object, "G");
  EXPECT_THROW((void)parse_glyph_attributes(""), InvalidInput);
  EXPECT_THROW((void)parse_glyph_attributes("income"), InvalidInput);
  EXPECT_THROW((void)parse_glyph_attributes("income=cube,=G"), InvalidInput);
}

TEST(GlyphLayout, ParseGridAndScatter) {
  EXPECT_TRUE(std::holds_alternative<GridLayout>(parse_glyph_layout("grid")));
  const auto xy = std::get<ScatterLayout>(parse_glyph_layout("xy:lon,lat"));
  EXPECT_EQ(xy.x_column, "lon");
  EXPECT_EQ(xy.y_column, "lat");
  EXPECT_THROW((void)parse_glyph_layout("xy:lon"), InvalidInput);
  EXPECT_THROW((void)parse_glyph_layout("map"), InvalidInput);
}

TEST(GlyphFormat, ByExtension) {
  EXPECT_EQ(glyph_format_of("a.PNG"), GlyphFormat::png);
  EXPECT_EQ(glyph_format_of("a.svg"), GlyphFormat::svg);
  EXPECT_EQ(glyph_format_of("a.html"), GlyphFormat::html);
  EXPECT_EQ(glyph_format_of("a.htm"), GlyphFormat::html);
  EXPECT_THROW((void)glyph_format_of("a.jpg"), InvalidInput);
  EXPECT_THROW((void)glyph_format_of("a"), InvalidInput);
}

TEST(Glyphs, RecordsBecomeWeightsWithTheBaseNeutral) {
  const GlyphPage page = plan_glyph_page(shape_set(), city_table(), small_glyphs());
  ASSERT_EQ(page.records, 4);
  ASSERT_EQ(page.tiles.size(), 3u + 4u);  // legend: base + 2 attributes, then the records
  EXPECT_EQ(page.tiles[0].weights, (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(page.tiles[1].weights, (std::vector<double>{1, 1, 0}));
  EXPECT_EQ(page.tiles[2].weights, (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(page.tiles[1].caption, (std::vector<std::string>{"width", "wide", "2 \u2013 6"}));
  for (int r = 0; r < 4; ++r) {
    const GlyphTile& t = page.tiles[3 + r];
    EXPECT_EQ(t.record, r);
    EXPECT_EQ(t.weights, (std::vector<double>{1, r % 2 ? 1.0 : 0.0, r / 2 ? 1.0 : 0.0}));
  }
  EXPECT_EQ(page.tiles[4].caption, (std::vector<std::string>{"B"}));
  EXPECT_EQ(page.tiles[4].values, "B\ncity: B\nwidth: 6\nheight: 10\nlon: 100\nlat: 0");
}

TEST(Glyphs, ARecordAtTheBaseRendersTheBaseAlone) {
  const GlyphOptions o = small_glyphs();
  const GlyphPage page = plan_glyph_page(shape_set(), city_table(), o);
  const Image image = draw_glyph_page(shape_set(), page, o);
  const GlyphTile& a = page.tiles[3];  // record 0: both columns at their minimum
  const Image base = MeshRenderer(shape_set().mesh(0)).render(page.tile);
  EXPECT_TRUE(tile_equals(image, a.x, a.y, base));
  EXPECT_GT(base.count_not(page.tile.background), 100);                     // the base is in the picture
  EXPECT_TRUE(tile_equals(image, page.tiles[0].x, page.tiles[0].y, base));  // and in the legend
}

TEST(Glyphs, AnAttributeAtItsMaximumRendersAsRenderDoes) {
  const GlyphOptions o = small_glyphs();
  const GlyphPage page = plan_glyph_page(shape_set(), city_table(), o);
  const Image image = draw_glyph_page(shape_set(), page, o);
  // Record 1: width at its maximum, height at its minimum -> the wide object, as `render` draws
  // the blend of those weights with the same camera.
  const GlyphTile& b = page.tiles[4];
  const std::vector<double> w = {0, 1, 0};
  const Image rendered = MeshRenderer(blend(shape_set(), w, o.blend)).render(page.tile);
  EXPECT_TRUE(tile_equals(image, b.x, b.y, rendered));
  // ... and that is not the base's picture.
  EXPECT_FALSE(tile_equals(image, b.x, b.y, MeshRenderer(shape_set().mesh(0)).render(page.tile)));
  // The common frame holds every glyph: here the wide object's box (the others fit inside it).
  const BoundingBox wide = bounding_box(shape_set().mesh(1));
  EXPECT_LT((page.tile.frame->min - wide.min).norm(), 1e-12);
  EXPECT_LT((page.tile.frame->max - wide.max).norm(), 1e-12);
}

TEST(Glyphs, AverageModeCountsTheNeutralShapeOnce) {
  GlyphOptions o = small_glyphs();
  o.blend.mode = BlendMode::average;
  const GlyphPage page = plan_glyph_page(shape_set(), city_table(), o);
  const Image image = draw_glyph_page(shape_set(), page, o);
  // Every attribute at its minimum: the base alone (not the error of weights summing to 0).
  EXPECT_TRUE(tile_equals(image, page.tiles[3].x, page.tiles[3].y,
                          MeshRenderer(blend(shape_set(), std::vector<double>{1, 0, 0}, o.blend)).render(page.tile)));
}

TEST(Glyphs, SvgHasALabelPerRecordAndTheLegendAsText) {
  const GlyphOptions o = small_glyphs();
  const DataTable table = city_table();
  const std::string svg = draw_glyphs(shape_set(), table, o, GlyphFormat::svg).bytes;
  auto count = [&](const std::string& what) {
    int n = 0;
    for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<text class=\"label\""), 4);
  EXPECT_EQ(count("<g class=\"glyph\""), 4);
  EXPECT_EQ(count("<image "), 7);  // 4 glyphs + 3 legend entries
  EXPECT_EQ(count("<text class=\"legend\""), 2 + 3 + 3);
  EXPECT_EQ(count("<text class=\"title\""), 1);
  EXPECT_NE(svg.find(">cities.csv: 4 records</text>"), std::string::npos);
  for (const char* city : {">A</text>", ">B</text>", ">C</text>", ">D</text>"})
    EXPECT_NE(svg.find(city), std::string::npos) << city;
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  const std::string html = draw_glyphs(shape_set(), table, o, GlyphFormat::html).bytes;
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>C\ncity: C\nwidth: 2\nheight: 30"), std::string::npos);
  EXPECT_NE(html.find("mouseenter"), std::string::npos);
}

TEST(Glyphs, SvgEscapesText) {
  GlyphOptions o = small_glyphs();
  o.title = "a < b & \"c\"";
  const std::string svg = draw_glyphs(shape_set(), city_table(), o, GlyphFormat::svg).bytes;
  EXPECT_NE(svg.find(">a &lt; b &amp; &quot;c&quot;</text>"), std::string::npos);
}

TEST(Glyphs, SameInputSameBytesWhateverTheBatch) {
  GlyphOptions o = small_glyphs();
  for (GlyphFormat f : {GlyphFormat::png, GlyphFormat::svg, GlyphFormat::html}) {
    o.batch = 3;
    const std::string a = draw_glyphs(shape_set(), city_table(), o, f).bytes;
    const std::string b = draw_glyphs(shape_set(), city_table(), o, f).bytes;
    o.batch = 1;
    const std::string c = draw_glyphs(shape_set(), city_table(), o, f).bytes;
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, c);
  }
}

TEST(Glyphs, GridSortsByAColumn) {
  GlyphOptions o = small_glyphs();
  o.label_column = "id";
  o.layout = GridLayout{.columns = 4, .sort_column = "lon"};
  const DataTable t = parse_csv("id,width,height,lon\na,1,1,30\nb,2,2,10\nc,3,3,20\nd,4,4,10\n", "t.csv");
  const GlyphPage page = plan_glyph_page(shape_set(), t, o);
  // lon ascending, ties in table order: b (10), d (10), c (20), a (30) from left to right.
  const auto x = [&](int record) { return page.tiles[3 + record].x; };
  EXPECT_LT(x(1), x(3));
  EXPECT_LT(x(3), x(2));
  EXPECT_LT(x(2), x(0));
  EXPECT_EQ(page.tiles[3].y, page.tiles[4].y);               // one row of 4
  o.layout = GridLayout{.columns = 2, .sort_column = "id"};  // a text column sorts as text
  const GlyphPage by_id = plan_glyph_page(shape_set(), t, o);
  const auto at = [&](int record) { return std::pair{by_id.tiles[3 + record].x, by_id.tiles[3 + record].y}; };
  EXPECT_EQ(at(0).second, at(1).second);  // a b
  EXPECT_LT(at(0).first, at(1).first);
  EXPECT_EQ(at(2).first, at(0).first);  // c d below
  EXPECT_GT(at(2).second, at(0).second);
  EXPECT_EQ(at(3).second, at(2).second);
}

TEST(Glyphs, ScatterPutsEachGlyphAtItsScaledPoint) {
  GlyphOptions o = small_glyphs();
  ScatterLayout xy{.x_column = "lon", .y_column = "lat", .width = 600, .height = 400};
  o.layout = xy;
  const DataTable t =
      parse_csv("city,width,height,lon,lat\nA,1,1,0,0\nB,2,2,100,0\nC,3,3,0,50\nD,4,4,40,20\n", "t.csv");
  const GlyphPage page = plan_glyph_page(shape_set(), t, o);
  ASSERT_TRUE(page.plot_area);
  EXPECT_EQ(page.overlaps, 0);
  const PageRect& area = *page.plot_area;
  EXPECT_EQ(area.width, 600);
  EXPECT_EQ(area.height, 400);
  const Footprint& f = page.footprint;
  const double lon[] = {0, 100, 0, 40}, lat[] = {0, 0, 50, 20};
  for (int r = 0; r < 4; ++r) {
    const double px = area.x + f.half_width + lon[r] / 100.0 * (area.width - 2 * f.half_width);
    const double py = area.y + f.above + (50.0 - lat[r]) / 50.0 * (area.height - f.above - f.below);
    const GlyphTile& tile = page.tiles[3 + r];
    EXPECT_NEAR(tile.x + 0.5 * o.tile.width, px, 0.5) << r;
    EXPECT_NEAR(tile.y + 0.5 * o.tile.height, py, 0.5) << r;
  }
  // The glyphs are drawn there: record D's picture at its tile.
  const Image image = draw_glyph_page(shape_set(), page, o);
  const GlyphTile& d = page.tiles[6];
  EXPECT_TRUE(tile_equals(image, d.x, d.y, MeshRenderer(blend(shape_set(), d.weights, o.blend)).render(page.tile)));
}

TEST(Glyphs, ScatterPushesCollidingGlyphsApart) {
  GlyphOptions o = small_glyphs();
  o.layout = ScatterLayout{.x_column = "lon", .y_column = "lat", .width = 400, .height = 300};
  const DataTable t =
      parse_csv("city,width,height,lon,lat\nA,1,1,10,10\nB,2,2,10,10\nC,3,3,11,10\nD,4,4,90,90\n", "t.csv");
  const GlyphPage page = plan_glyph_page(shape_set(), t, o);
  EXPECT_EQ(page.overlaps, 0);
  std::vector<Eigen::Vector2d> centres;
  for (int r = 0; r < 4; ++r)
    centres.emplace_back(page.tiles[3 + r].x + 0.5 * o.tile.width, page.tiles[3 + r].y + 0.5 * o.tile.height);
  // Integer pixel positions may bring pushed-apart neighbours within rounding of each other.
  Footprint shrunk = page.footprint;
  shrunk.half_width -= 1, shrunk.above -= 0.5, shrunk.below -= 0.5;
  EXPECT_EQ(count_overlaps(centres, shrunk), 0);
}

TEST(Glyphs, BadTablesNameTheRowAndColumn) {
  const GlyphOptions o = small_glyphs();
  auto message = [&](const std::string& csv, GlyphOptions options) {
    try {
      (void)plan_glyph_page(shape_set(), parse_csv(csv, "bad.csv"), options);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = message("city,width,height\nA,1,2\nB,,3\n", o);
  EXPECT_NE(missing.find("bad.csv:3: record 1, column 'width': missing value"), std::string::npos) << missing;
  const std::string text = message("city,width,height\nA,1,2\nB,2,3\n\nC,4,\"x y\"\n", o);
  EXPECT_NE(text.find("bad.csv:5: record 2, column 'height': 'x y' is not a finite number"), std::string::npos) << text;
  const std::string column = message("city,width,tall\nA,1,2\n", o);
  EXPECT_NE(column.find("bad.csv: no column 'height'"), std::string::npos) << column;
  GlyphOptions unknown = o;
  unknown.attributes[1].object = "cone";
  EXPECT_NE(message("city,width,height\nA,1,2\n", unknown).find("no object named 'cone'"), std::string::npos);
  GlyphOptions base = o;
  base.attributes[1].object = "round";
  EXPECT_NE(message("city,width,height\nA,1,2\n", base).find("is the base"), std::string::npos);
  GlyphOptions twice = o;
  twice.attributes[1].object = "wide";
  EXPECT_NE(message("city,width,height\nA,1,2\n", twice).find("has two columns"), std::string::npos);
  GlyphOptions label = o;
  label.label_column = "name";
  EXPECT_NE(message("city,width,height\nA,1,2\n", label).find("no column 'name'"), std::string::npos);
  GlyphOptions xy = o;
  xy.layout = ScatterLayout{.x_column = "width", .y_column = "city"};
  EXPECT_NE(message("city,width,height\nA,1,2\n", xy).find("bad.csv:2: record 0, column 'city'"), std::string::npos);
  EXPECT_NE(message("city,width,height\n", o).find("no records"), std::string::npos);
}

TEST(Glyphs, RefusesAPageBeyondTheLimit) {
  GlyphOptions o = small_glyphs();
  o.layout = ScatterLayout{.x_column = "lon", .y_column = "lat", .width = 16000, .height = 16000};
  EXPECT_THROW((void)plan_glyph_page(shape_set(), city_table(), o), InvalidInput);
}

TEST(Glyphs, RankNormalizationSpreadsTheRecords) {
  GlyphOptions o = small_glyphs();
  o.weights.normalization = Normalization::rank;
  const DataTable t = parse_csv("city,width,height\nA,1,5\nB,1000,5\nC,2,5\n", "t.csv");
  const GlyphPage page = plan_glyph_page(shape_set(), t, o);
  EXPECT_EQ(page.tiles[3].weights, (std::vector<double>{1, 0.0, 0}));
  EXPECT_EQ(page.tiles[4].weights, (std::vector<double>{1, 1.0, 0}));
  EXPECT_EQ(page.tiles[5].weights, (std::vector<double>{1, 0.5, 0}));
}

}  // namespace
}  // namespace mm
