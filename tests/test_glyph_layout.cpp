// Grid and scatter layouts of glyphs (render/glyph_layout.h).
#include <gtest/gtest.h>

#include <random>

#include "multimorph/render/glyph_layout.h"

namespace mm {
namespace {

TEST(GlyphLayout, GridColumnsMakeANearSquareBlock) {
  EXPECT_EQ(grid_columns(1, 10, 10), 1);
  EXPECT_EQ(grid_columns(100, 10, 10), 10);
  EXPECT_EQ(grid_columns(101, 10, 10), 11);
  EXPECT_EQ(grid_columns(150, 10, 10), 13);
  EXPECT_EQ(grid_columns(100, 10, 40), 20);  // tall cells: more of them a row
  EXPECT_EQ(grid_columns(3, 100, 1), 1);
}

TEST(GlyphLayout, GridCellsFillRowsLeftToRight) {
  const auto cells = grid_cells(5, 2, 30, 20, {5, 7});
  ASSERT_EQ(cells.size(), 5u);
  EXPECT_EQ(cells[0], Eigen::Vector2d(5, 7));
  EXPECT_EQ(cells[1], Eigen::Vector2d(35, 7));
  EXPECT_EQ(cells[2], Eigen::Vector2d(5, 27));
  EXPECT_EQ(cells[4], Eigen::Vector2d(5, 47));
}

TEST(GlyphLayout, ScatterScalesIntoTheAreaWithYUp) {
  const PageRect area{.x = 10, .y = 20, .width = 200, .height = 100};
  const Footprint f{.half_width = 10, .above = 5, .below = 15};
  const std::vector<double> x = {-1, 3, 1}, y = {0, 10, 5};
  const auto p = scatter_points(x, y, area, f);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], Eigen::Vector2d(20, 20 + 100 - 15));  // smallest x at the left, smallest y at the bottom
  EXPECT_EQ(p[1], Eigen::Vector2d(200, 25));            // largest at the right and the top
  EXPECT_EQ(p[2], Eigen::Vector2d(110, 65));            // the middle of both ranges
  const std::vector<double> same = {4, 4};
  const auto constant = scatter_points(same, same, area, f);
  EXPECT_EQ(constant[0], Eigen::Vector2d(110, 65));
}

TEST(GlyphLayout, SeparationMovesOnlyWhatCollides) {
  const PageRect area{.x = 0, .y = 0, .width = 1000, .height = 1000};
  const Footprint f{.half_width = 10, .above = 10, .below = 20};
  std::vector<Eigen::Vector2d> p = {{100, 100}, {100, 100}, {105, 110}, {500, 500}, {40, 800}};
  const auto before = p;
  EXPECT_EQ(count_overlaps(p, f), 3);
  EXPECT_EQ(separate_footprints(p, f, area), 0);
  EXPECT_EQ(count_overlaps(p, f), 0);
  EXPECT_EQ(p[3], before[3]);  // far from the others: not moved
  EXPECT_EQ(p[4], before[4]);
  EXPECT_NE(p[0], p[1]);  // coincident points come apart
  auto again = before;
  (void)separate_footprints(again, f, area);
  EXPECT_EQ(again, p);  // deterministic
}

TEST(GlyphLayout, SeparationKeepsGlyphsInTheArea) {
  const PageRect area{.x = 50, .y = 50, .width = 300, .height = 200};
  const Footprint f{.half_width = 10, .above = 10, .below = 10};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(60), y(60);
  for (size_t i = 0; i < x.size(); ++i) x[i] = u(rng), y[i] = u(rng) * u(rng);  // crowded at the bottom
  auto p = scatter_points(x, y, area, f);
  EXPECT_GT(count_overlaps(p, f), 0);
  EXPECT_EQ(separate_footprints(p, f, area), 0);  // 60 of 150 cells' room: they fit
  for (const auto& q : p) {
    EXPECT_GE(q.x(), area.x + f.half_width - 1e-9);
    EXPECT_LE(q.x(), area.right() - f.half_width + 1e-9);
    EXPECT_GE(q.y(), area.y + f.above - 1e-9);
    EXPECT_LE(q.y(), area.bottom() - f.below + 1e-9);
  }
  // More glyphs than the area holds: the overlaps left are reported.
  std::vector<Eigen::Vector2d> many(200, Eigen::Vector2d(200, 150));
  EXPECT_GT(separate_footprints(many, f, area), 0);
}

}  // namespace
}  // namespace mm
