// Grid and scatter layouts of glyphs (glyph_layout.h).
#include "multimorph/render/glyph_layout.h"

#include <algorithm>
#include <cmath>

namespace mm {

int grid_columns(int n, double cell_width, double cell_height) {
  if (n <= 1) return 1;
  const int c = static_cast<int>(std::ceil(std::sqrt(n * cell_height / cell_width) - 1e-9));
  return std::clamp(c, 1, n);
}

std::vector<Eigen::Vector2d> grid_cells(int n, int columns, double cell_width, double cell_height,
                                        Eigen::Vector2d origin) {
  std::vector<Eigen::Vector2d> cells;
  cells.reserve(n);
  for (int i = 0; i < n; ++i)
    cells.push_back(origin + Eigen::Vector2d((i % columns) * cell_width, (i / columns) * cell_height));
  return cells;
}

namespace {

// Where value v of the range [lo, hi] goes on [from, to]; the middle for a constant range.
double scale(double v, double lo, double hi, double from, double to) {
  if (!(hi > lo)) return 0.5 * (from + to);
  return from + (v - lo) / (hi - lo) * (to - from);
}

bool overlap(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Footprint& f) {
  return std::abs(a.x() - b.x()) < 2.0 * f.half_width && std::abs(a.y() - b.y()) < f.above + f.below;
}

void clamp_into(Eigen::Vector2d& p, const Footprint& f, const PageRect& area) {
  p.x() = std::clamp(p.x(), area.x + f.half_width, std::max(area.x + f.half_width, area.right() - f.half_width));
  p.y() = std::clamp(p.y(), area.y + f.above, std::max(area.y + f.above, area.bottom() - f.below));
}

}  // namespace

std::vector<Eigen::Vector2d> scatter_points(std::span<const double> x, std::span<const double> y, const PageRect& area,
                                            const Footprint& f) {
  std::vector<Eigen::Vector2d> points;
  if (x.empty()) return points;
  const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
  const auto [ylo, yhi] = std::minmax_element(y.begin(), y.end());
  points.reserve(x.size());
  for (size_t i = 0; i < x.size(); ++i)
    points.emplace_back(scale(x[i], *xlo, *xhi, area.x + f.half_width, area.right() - f.half_width),
                        scale(y[i], *ylo, *yhi, area.bottom() - f.below, area.y + f.above));
  return points;
}

namespace {

// The points placed so far, bucketed by footprint-sized cells, so that the ones a footprint could
// overlap are in the 3 × 3 cells around its own.
class PlacedFootprints {
 public:
  PlacedFootprints(const Footprint& f, const PageRect& area)
      : f_(f), area_(area), cell_w_(2.0 * f.half_width), cell_h_(f.above + f.below) {
    columns_ = static_cast<int>(area.width / cell_w_) + 1;
    rows_ = static_cast<int>(area.height / cell_h_) + 1;
    cells_.resize(static_cast<size_t>(columns_) * rows_);
  }
  [[nodiscard]] bool free(const Eigen::Vector2d& p) const {
    const auto [c, r] = cell_of(p);
    for (int j = std::max(0, r - 1); j <= std::min(rows_ - 1, r + 1); ++j)
      for (int i = std::max(0, c - 1); i <= std::min(columns_ - 1, c + 1); ++i)
        for (const Eigen::Vector2d& q : cells_[static_cast<size_t>(j) * columns_ + i])
          if (overlap(p, q, f_)) return false;
    return true;
  }
  void add(const Eigen::Vector2d& p) {
    const auto [c, r] = cell_of(p);
    cells_[static_cast<size_t>(r) * columns_ + c].push_back(p);
  }

 private:
  [[nodiscard]] std::pair<int, int> cell_of(const Eigen::Vector2d& p) const {
    return {std::clamp(static_cast<int>(std::floor((p.x() - area_.x) / cell_w_)), 0, columns_ - 1),
            std::clamp(static_cast<int>(std::floor((p.y() - area_.y) / cell_h_)), 0, rows_ - 1)};
  }
  Footprint f_;
  PageRect area_;
  double cell_w_, cell_h_;
  int columns_ = 0, rows_ = 0;
  std::vector<std::vector<Eigen::Vector2d>> cells_;
};

}  // namespace

int separate_footprints(std::vector<Eigen::Vector2d>& points, const Footprint& f, const PageRect& area) {
  const size_t n = points.size();
  if (n == 0 || !(f.half_width > 0.0) || !(f.above + f.below > 0.0)) return 0;
  for (Eigen::Vector2d& p : points) clamp_into(p, f, area);
  // Glyphs that collide with none stay where they are; the others, in order, move to the
  // nearest free place on rings of growing size around their point.
  std::vector<char> collides(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (overlap(points[i], points[j], f)) collides[i] = collides[j] = 1;
  PlacedFootprints placed(f, area);
  for (size_t i = 0; i < n; ++i)
    if (!collides[i]) placed.add(points[i]);
  const double step = std::max(1.0, std::min(2.0 * f.half_width, f.above + f.below) / 8.0);
  const int max_ring = static_cast<int>(std::ceil(std::max(area.width, area.height) / step));
  std::vector<std::pair<double, Eigen::Vector2d>> ring;
  for (size_t i = 0; i < n; ++i) {
    if (!collides[i]) continue;
    const Eigen::Vector2d home = points[i];
    bool found = placed.free(home);
    for (int k = 1; k <= max_ring && !found; ++k) {
      ring.clear();  // the square ring at k steps, nearest first (ties in a fixed order)
      for (int a = -k; a <= k; ++a)
        for (int b = -k; b <= k; ++b) {
          if (std::max(std::abs(a), std::abs(b)) != k) continue;
          Eigen::Vector2d q = home + step * Eigen::Vector2d(a, b);
          const Eigen::Vector2d unclamped = q;
          clamp_into(q, f, area);
          if (q != unclamped) continue;  // outside the area: that place is on another ring
          ring.emplace_back((q - home).squaredNorm(), q);
        }
      std::stable_sort(ring.begin(), ring.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [d2, q] : ring)
        if (placed.free(q)) {
          points[i] = q;
          found = true;
          break;
        }
    }
    placed.add(points[i]);  // where no place is free it stays at its point, overlapping
  }
  return count_overlaps(points, f);
}

int count_overlaps(const std::vector<Eigen::Vector2d>& points, const Footprint& f) {
  int count = 0;
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j) count += overlap(points[i], points[j], f) ? 1 : 0;
  return count;
}

}  // namespace mm
