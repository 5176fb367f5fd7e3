// Tests of render/render.h, render/image.h and render/contact_sheet.h: geometry of the picture
// (a sphere is a disk of the projected radius), wireframe, overlay, determinism, PNG bytes, sheets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multimorph/core/compatible_set.h"
#include "multimorph/core/errors.h"
#include "multimorph/render/contact_sheet.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"
#include "multimorph/render/text.h"
#include "multimorph/shapes/shapes.h"
#include "test_meshes.h"

namespace mm {
namespace {

TriMesh sphere(int resolution = 48) { return make_shape("sphere", {.resolution = resolution}); }

double mean_radius(const TriMesh& m, const Vec3& c) {
  double r = 0.0;
  for (const Vec3& p : m.positions) r += (p - c).norm();
  return r / m.num_vertices();
}

TEST(Render, SphereIsADiskOfTheProjectedRadius) {
  const TriMesh mesh = sphere(64);
  for (const auto& [w, h, az, el] : {std::tuple{400, 300, 30.0, 20.0}, std::tuple{240, 320, -75.0, 60.0}}) {
    RenderOptions o{.width = w, .height = h, .azimuth_deg = az, .elevation_deg = el, .supersample = 1};
    const Image image = render(mesh, o);
    const BoundingBox box = bounding_box(mesh);
    const Camera cam = fit_camera(box, o);
    const double d = (cam.eye - box.center()).norm();
    const double r = mean_radius(mesh, box.center());
    const double rho = cam.focal_px * std::tan(std::asin(r / d));  // silhouette radius in pixels
    const double expected = std::numbers::pi * rho * rho;
    const long covered = image.count_not(o.background);
    EXPECT_NEAR(covered / expected, 1.0, 0.03) << w << "x" << h << " rho " << rho;
    // The disk is centred and fits the image (the camera is fitted to the bounding sphere).
    double sx = 0, sy = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (image.at(x, y) != o.background) sx += x + 0.5, sy += y + 0.5;
    EXPECT_NEAR(sx / covered, 0.5 * w, 1.0);
    EXPECT_NEAR(sy / covered, 0.5 * h, 1.0);
    EXPECT_LT(2 * rho, std::min(w, h));
    const Eigen::Vector2d c = cam.project(box.center());
    EXPECT_NEAR(c.x(), 0.5 * w, 1e-9);
    EXPECT_NEAR(c.y(), 0.5 * h, 1e-9);
  }
}

TEST(Render, ShadingIsLitFromTheUpperLeft) {
  const Image image = render(sphere(), {.width = 200, .height = 200, .azimuth_deg = 0, .elevation_deg = 0});
  auto lum = [&](int x, int y) {
    const Color c = image.at(x, y);
    return c.r + c.g + c.b;
  };
  EXPECT_GT(lum(80, 80), lum(120, 120));
  EXPECT_GT(lum(100, 100), lum(130, 100));
}

TEST(Render, WireframeChangesPixelsInsideTheSilhouetteOnly) {
  const TriMesh mesh = sphere(16);
  RenderOptions o{.width = 320, .height = 240};
  const Image plain = render(mesh, o);
  o.wireframe = true;
  const Image wire = render(mesh, o);
  long changed = 0, dark = 0;
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width; ++x) {
      if (plain.at(x, y) == o.background) EXPECT_EQ(wire.at(x, y), o.background);
      changed += plain.at(x, y) != wire.at(x, y);
      dark += wire.at(x, y) == o.wire_color;
    }
  EXPECT_GT(changed, plain.count_not(o.background) / 20);
  EXPECT_GT(dark, 100);
  EXPECT_EQ(plain.count_not(o.background), wire.count_not(o.background));
}

TEST(Render, SameInputSameBytesOnAnyThreadCount) {
  const TriMesh mesh = make_shape("letter_g", {.resolution = 24});
  RenderOptions o{.width = 300, .height = 200, .wireframe = true};
  const std::string a = encode_png(render(mesh, o));
  const std::string b = encode_png(render(mesh, o));
  EXPECT_EQ(a, b);
  o.threads = 1;
  EXPECT_EQ(encode_png(render(mesh, o)), a);
  o.threads = 3;
  EXPECT_EQ(encode_png(render(mesh, o)), a);
}

TEST(Render, OverlayShowsWhicheverMeshIsHitFirst) {
  const TriMesh mesh = sphere(24);
  TriMesh outer = mesh, inner = mesh;
  for (Vec3& p : outer.positions) p *= 1.02;
  for (Vec3& p : inner.positions) p *= 0.98;
  // Default colours: the mesh is warm (r > b), the overlay blue (b > r).
  auto blue_fraction = [](const Image& im, Color bg) {
    long blue = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) blue += im.at(x, y) != bg && im.at(x, y).b > im.at(x, y).r;
    return static_cast<double>(blue) / im.count_not(bg);
  };
  const RenderOptions o{.width = 160, .height = 120};
  EXPECT_GT(blue_fraction(render(mesh, o, &outer), o.background), 0.99);
  EXPECT_LT(blue_fraction(render(mesh, o, &inner), o.background), 0.01);
  const MeshRenderer r(mesh, &outer);
  EXPECT_NEAR(r.bounds().max.x(), bounding_box(outer).max.x(), 1e-12);
}

TEST(Render, FrameGivesSeveralMeshesOneScale) {
  const TriMesh big = sphere(24);
  TriMesh small = big;
  for (Vec3& p : small.positions) p *= 0.5;
  RenderOptions o{.width = 160, .height = 120, .supersample = 1};
  o.frame = bounding_box(big);
  const double ratio =
      static_cast<double>(render(small, o).count_not(o.background)) / render(big, o).count_not(o.background);
  EXPECT_NEAR(ratio, 0.25, 0.03);
  o.frame.reset();  // fitted to itself, the small one fills the picture as the big one does
  EXPECT_NEAR(static_cast<double>(render(small, o).count_not(o.background)) / render(big, o).count_not(o.background),
              1.0, 0.03);
}

TEST(Render, BadInputThrowsTheDocumentedErrors) {
  EXPECT_THROW((void)render(TriMesh{}), TopologyError);
  TriMesh nan = test::octahedron();
  nan.positions[0].x() = std::nan("");
  EXPECT_THROW((void)render(nan), TopologyError);
  TriMesh bad_index = test::octahedron();
  bad_index.triangles[0][1] = 99;
  EXPECT_THROW((void)render(bad_index), TopologyError);
  EXPECT_THROW((void)render(test::octahedron(), {.width = 0}), InvalidInput);
  EXPECT_THROW((void)render(test::octahedron(), {.elevation_deg = 90}), InvalidInput);
  EXPECT_THROW((void)render(test::octahedron(), {.supersample = 5}), InvalidInput);
}

// ---------------------------------------------------------------------------------------------

TEST(Image, PngHasTheSignatureAndSize) {
  Image im(7, 5, {1, 2, 3});
  im.set(6, 4, {200, 100, 50});
  EXPECT_EQ(im.at(6, 4), (Color{200, 100, 50}));
  EXPECT_EQ(im.count_not({1, 2, 3}), 1);
  const std::string png = encode_png(im);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 7u);
  EXPECT_EQ(be32(20), 5u);
  EXPECT_EQ(png, encode_png(im));
  EXPECT_THROW(Image(0, 3), InvalidInput);
}

TEST(Image, ParsesColours) {
  EXPECT_EQ(parse_color("#ff8000"), (Color{255, 128, 0}));
  EXPECT_EQ(parse_color("#0A0b0C"), (Color{10, 11, 12}));
  EXPECT_EQ(parse_color("1,2,3"), (Color{1, 2, 3}));
  EXPECT_EQ(parse_color("255, 0, 7"), (Color{255, 0, 7}));
  for (const char* bad : {"", "#fff", "#gg0000", "1,2", "1,2,3,4", "256,0,0", "-1,0,0", "red", "1,2,3x"})
    EXPECT_THROW((void)parse_color(bad), InvalidInput) << bad;
}

TEST(Image, DrawsTextAndRectangles) {
  Image im(100, 20, {255, 255, 255});
  draw_text(im, 2, 2, "Ab 0.25", {0, 0, 0}, 11);
  const long ink = im.count_not({255, 255, 255});
  EXPECT_GT(ink, 30);
  Image twice(200, 40, {255, 255, 255});
  draw_text(twice, 2, 2, "Ab 0.25", {0, 0, 0}, 22);
  EXPECT_GT(twice.count_not({255, 255, 255}), 3 * ink);
  EXPECT_GT(text_width("Ab 0.25", 22), text_width("Ab 0.25", 11));
  EXPECT_GT(text_width("Ab 0.25 and more", 11), text_width("Ab 0.25", 11));
  EXPECT_GE(line_height(11), 11);
  // Different characters are different glyphs; a character outside the font still draws.
  Image a(20, 20, {}), b(20, 20, {}), c(20, 20, {});
  draw_text(a, 0, 0, "1", {255, 0, 0}, 14);
  draw_text(b, 0, 0, "7", {255, 0, 0}, 14);
  draw_text(c, 0, 0, "\x7f", {255, 0, 0}, 14);
  EXPECT_NE(a.pixels, b.pixels);
  fill_rect(im, 90, 15, 50, 50, {1, 1, 1});  // clipped
  EXPECT_EQ(im.at(99, 19), (Color{1, 1, 1}));
  Image small(4, 4, {9, 9, 9});
  blit(im, small, -2, -2);
  EXPECT_EQ(im.at(1, 1), (Color{9, 9, 9}));
}

// Labels use DejaVu Sans (fonts-dejavu-core, installed by scripts/setup.sh): mixed case, anti-aliased
// (grey levels between ink and paper), any UTF-8 the font has, deterministic.
TEST(Image, TrueTypeTextHasCaseAndAntiAliasing) {
  ASSERT_TRUE(have_font()) << kFontPath << " is missing (scripts/setup.sh installs fonts-dejavu-core)";
  Image lower(40, 30, {255, 255, 255}), upper(40, 30, {255, 255, 255});
  draw_text(lower, 2, 2, "duck", {0, 0, 0}, 16);
  draw_text(upper, 2, 2, "DUCK", {0, 0, 0}, 16);
  EXPECT_NE(lower.pixels, upper.pixels);
  bool grey = false;
  for (std::uint8_t v : lower.pixels) grey = grey || (v > 20 && v < 235);
  EXPECT_TRUE(grey);
  Image accent(40, 30, {255, 255, 255}), plain(40, 30, {255, 255, 255});
  draw_text(accent, 2, 2, "é", {0, 0, 0}, 16);
  draw_text(plain, 2, 2, "e", {0, 0, 0}, 16);
  EXPECT_GT(accent.count_not({255, 255, 255}), plain.count_not({255, 255, 255}));
  Image again(40, 30, {255, 255, 255});
  draw_text(again, 2, 2, "duck", {0, 0, 0}, 16);
  EXPECT_EQ(again.pixels, lower.pixels);
}

// ---------------------------------------------------------------------------------------------

// Pixels of tile (c, r) of a sheet of tile.width x tile.height tiles that are not background.
long tile_ink(const Image& sheet, const RenderOptions& tile, int c, int r) {
  long n = 0;
  for (int y = r * tile.height; y < (r + 1) * tile.height; ++y)
    for (int x = c * tile.width; x < (c + 1) * tile.width; ++x) n += sheet.at(x, y) != tile.background;
  return n;
}

CompatibleSet three_spheres() {
  const TriMesh s = sphere(12);
  std::vector<TriMesh> meshes(3, s);
  for (Vec3& p : meshes[1].positions) p.x() *= 1.6;
  for (Vec3& p : meshes[2].positions) p.y() *= 0.5;
  return make_compatible_set(meshes, {"round", "wide", "flat"});
}

TEST(ContactSheet, PolygonSheetShowsEveryObjectInThePolygonsShape) {
  const CompatibleSet set = three_spheres();
  SheetOptions o{.tile = {.width = 40, .height = 40, .supersample = 1}, .grid = 5};
  const Image sheet = polygon_sheet(set, o);
  ASSERT_EQ(sheet.width, 200);
  ASSERT_EQ(sheet.height, 200);
  auto tile_ink = [&](int c, int r) { return mm::tile_ink(sheet, o.tile, c, r); };
  // Triangle with object 0 at the top: the top-centre, bottom-left and bottom-right cells hold
  // the objects, the top corners are outside.
  EXPECT_GT(tile_ink(2, 0), 100);
  EXPECT_GT(tile_ink(0, 4), 100);
  EXPECT_GT(tile_ink(4, 4), 100);
  EXPECT_EQ(tile_ink(0, 0), 0);
  EXPECT_EQ(tile_ink(4, 0), 0);
  EXPECT_GT(tile_ink(2, 2), 100);
  EXPECT_EQ(encode_png(sheet), encode_png(polygon_sheet(set, o)));
  EXPECT_THROW((void)polygon_sheet(set, {.grid = 2}), InvalidInput);
}

TEST(ContactSheet, PairsSheetHasARowPerPair) {
  const CompatibleSet set = three_spheres();
  SheetOptions o{.tile = {.width = 32, .height = 24, .supersample = 1}, .grid = 4, .labels = false};
  const Image sheet = pairs_sheet(set, o);
  EXPECT_EQ(sheet.width, 4 * 32);
  EXPECT_EQ(sheet.height, 3 * 24);
  // Row 0 (round -> wide): the last tile is wider than the first.
  auto width_at = [&](int c, int r) {
    int lo = 1 << 30, hi = -1;
    for (int y = r * 24; y < (r + 1) * 24; ++y)
      for (int x = c * 32; x < (c + 1) * 32; ++x)
        if (sheet.at(x, y) != o.tile.background)
          lo = std::min(lo, x), hi = std::max(hi, x);
    return hi - lo;
  };
  EXPECT_GT(width_at(3, 0), width_at(0, 0));
  const CompatibleSet two = make_compatible_set({set.mesh(0), set.mesh(1)}, {"a", "b"});
  EXPECT_EQ(polygon_sheet(two, o).height, 24);  // n = 2: one pair
  EXPECT_THROW((void)pairs_sheet(two, {.grid = 1}), InvalidInput);
}

// A tiny object beside a large one: in one common frame it is a few pixels; framed on its own
// (SheetFrame::each, and automatic: sizes 50x apart) it fills its tile like the large one does.
TEST(ContactSheet, EachTileFramedOnItsOwnShowsASmallObject) {
  const TriMesh s = sphere(12);
  std::vector<TriMesh> meshes(2, s);
  for (Vec3& p : meshes[1].positions) p *= 0.02;
  const CompatibleSet set = make_compatible_set(meshes, {"large", "tiny"});
  SheetOptions o{.tile = {.width = 40, .height = 40, .supersample = 1}, .grid = 3, .labels = false};
  const Image automatic = pairs_sheet(set, o);
  o.frame = SheetFrame::common;
  const Image common = pairs_sheet(set, o);
  o.frame = SheetFrame::each;
  const Image each = pairs_sheet(set, o);
  EXPECT_EQ(automatic.pixels, each.pixels);
  EXPECT_EQ(sheet_frame(set, SheetFrame::automatic), SheetFrame::each);
  EXPECT_EQ(sheet_frame(three_spheres(), SheetFrame::automatic), SheetFrame::common);  // one size: one scale
  EXPECT_LT(tile_ink(common, o.tile, 2, 0), 10);
  EXPECT_GT(tile_ink(each, o.tile, 2, 0), 200);
  EXPECT_EQ(tile_ink(each, o.tile, 0, 0), tile_ink(common, o.tile, 0, 0));  // the large one frames both ways alike
}

TEST(ContactSheet, SheetsBeyondTheLimitAreRefusedBeforeAnyWork) {
  const CompatibleSet set = three_spheres();
  // 50 × 50 tiles of 256²: 12800² pixels (164 megapixels); 10⁵ cells would be 10¹⁰ before the tiles.
  for (int grid : {50, 100000}) {
    try {
      (void)polygon_sheet(set, {.grid = grid});
      ADD_FAILURE() << grid;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("megapixels"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)pairs_sheet(set, {.tile = {.width = 4096, .height = 4096}, .grid = 9}), InvalidInput);
  EXPECT_EQ(polygon_sheet(set, {.tile = {.width = 8, .height = 8, .supersample = 1}, .grid = 39}).width, 312);
}

TEST(ContactSheet, LabelledSheetFramesEachRowByItsOwnTiles) {
  const TriMesh small = sphere(16);
  TriMesh big = small;
  for (Vec3& p : big.positions) p *= 10.0;
  SheetOptions o{.tile = {.width = 48, .height = 48, .supersample = 1}, .labels = false};
  // Row 0: one small sphere, shorter than row 1 (a small and a big one, framed together).
  const Image sheet = labelled_sheet({{{small, {"a"}}}, {{small, {"b"}}, {big, {"c"}}}}, o);
  ASSERT_EQ(sheet.width, 96);
  ASSERT_EQ(sheet.height, 96);
  auto tile_ink = [&](int c, int r) { return mm::tile_ink(sheet, o.tile, c, r); };
  EXPECT_EQ(tile_ink(1, 0), 0);                    // the short row leaves background
  EXPECT_GT(tile_ink(0, 0), 20 * tile_ink(0, 1));  // alone it fills its tile; beside the big one it is small
  EXPECT_GT(tile_ink(1, 1), 300);
  o.labels = true;
  const Image labelled = labelled_sheet({{{small, {"a"}}}, {{small, {"b"}}, {big, {"c"}}}}, o);
  EXPECT_NE(encode_png(labelled), encode_png(sheet));
  EXPECT_THROW((void)labelled_sheet({}, o), InvalidInput);
  EXPECT_THROW((void)labelled_sheet({{}}, o), InvalidInput);
}

}  // namespace
}  // namespace mm
