#pragma once
//! Where the glyphs of a data table go on a page (render/glyphs.h): a grid of cells, or a scatter
//! plot whose two data columns give each glyph's point, with glyphs that collide pushed apart.
//! Page coordinates are pixels, x right and y down, as in an image.
#include <Eigen/Core>
#include <span>
#include <vector>

namespace mm {

//! An axis-aligned rectangle of the page: top-left corner and size.
struct PageRect {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
  [[nodiscard]] double right() const { return x + width; }
  [[nodiscard]] double bottom() const { return y + height; }
};

//! What one glyph covers around its point (the centre of its picture): its picture's half width
//! to either side, and how far it reaches above and below the point (its label hangs below).
struct Footprint {
  double half_width = 0.0;
  double above = 0.0;
  double below = 0.0;
};

//! The number of grid columns that makes n cells of `cell_width` × `cell_height` the most nearly
//! square block: ceil(sqrt(n · cell_height / cell_width)), at least 1 and at most n.
[[nodiscard]] int grid_columns(int n, double cell_width, double cell_height);

//! The top-left corners of n cells in rows of `columns` (left to right, then top to bottom),
//! starting at `origin`. \pre columns >= 1.
[[nodiscard]] std::vector<Eigen::Vector2d> grid_cells(int n, int columns, double cell_width, double cell_height,
                                                      Eigen::Vector2d origin);

//! The points of a scatter plot: data x from its smallest to its largest value across the area
//! (left to right), data y from its largest to its smallest (top to bottom: larger y is up, as on
//! a map), each at the place where the footprint still lies inside `area`:
//!   px = area.x + hw + (x − xmin)/(xmax − xmin) · (area.width − 2 hw),
//!   py = area.y + above + (ymax − y)/(ymax − ymin) · (area.height − above − below).
//! A constant column puts every point in the middle of that axis.
//! \pre x.size() == y.size(), the area at least as large as the footprint, finite values.
[[nodiscard]] std::vector<Eigen::Vector2d> scatter_points(std::span<const double> x, std::span<const double> y,
                                                          const PageRect& area, const Footprint& footprint);

//! Moves glyphs whose footprints overlap to free places, each kept inside `area`: the glyphs that
//! collide with no other stay at their points; the others, in order, go to the nearest place where
//! they overlap none placed so far (searched on square rings of growing size around the point, a
//! step of 1/8 of the footprint's smaller side). Deterministic. Returns the pairs that still overlap
//! (0 unless the area has no free place left).
int separate_footprints(std::vector<Eigen::Vector2d>& points, const Footprint& footprint, const PageRect& area);

//! Pairs of footprints at `points` that overlap (touching edges do not).
[[nodiscard]] int count_overlaps(const std::vector<Eigen::Vector2d>& points, const Footprint& footprint);

}  // namespace mm
