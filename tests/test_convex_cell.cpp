// The triangulation of one overlay cell (compat/detail/convex_cell.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multimorph/compat/detail/convex_cell.h"

namespace mm {
namespace {

// k directions on a small circle around +z, counter-clockwise seen from outside; `stretch`
// squeezes the polygon along y.
std::vector<Vec3> ring(int k, double stretch = 1.0) {
  std::vector<Vec3> dir;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * i / k;
    dir.push_back(Vec3(0.1 * std::cos(a), 0.1 * stretch * std::sin(a), 1).normalized());
  }
  return dir;
}

double smallest_angle(const std::vector<Tri>& tris, const std::vector<Vec3>& dir) {
  double smallest = 10;
  for (const Tri& t : tris)
    for (int c = 0; c < 3; ++c) {
      const Vec3 u = dir[t[(c + 1) % 3]] - dir[t[c]], v = dir[t[(c + 2) % 3]] - dir[t[c]];
      smallest = std::min(smallest, std::atan2(u.cross(v).norm(), u.dot(v)));
    }
  return smallest;
}

TEST(ConvexCell, FanOfKMinusTwoCounterClockwiseTriangles) {
  for (int k = 3; k <= 9; ++k) {
    const std::vector<Vec3> dir = ring(k);
    std::vector<int> poly(k);
    for (int i = 0; i < k; ++i) poly[i] = i;
    std::vector<Tri> out;
    detail::triangulate_convex_cell(poly, dir, out);
    ASSERT_EQ(static_cast<int>(out.size()), k - 2);
    for (const Tri& t : out) EXPECT_GT(dir[t[0]].dot(dir[t[1]].cross(dir[t[2]])), 0) << "k " << k;
  }
}

TEST(ConvexCell, SameTrianglesWhereverTheTraceStarts) {
  const std::vector<Vec3> dir = ring(7, 0.4);
  std::vector<Tri> first;
  detail::triangulate_convex_cell({0, 1, 2, 3, 4, 5, 6}, dir, first);
  for (int start = 1; start < 7; ++start) {
    std::vector<int> poly;
    for (int i = 0; i < 7; ++i) poly.push_back((start + i) % 7);
    std::vector<Tri> out;
    detail::triangulate_convex_cell(poly, dir, out);
    EXPECT_EQ(out, first) << "start " << start;
  }
}

TEST(ConvexCell, MaximizesTheSmallestAngle) {
  // A long thin quadrilateral: the short diagonal gives angles larger than the long one.
  const std::vector<Vec3> dir = {Vec3(-0.2, 0, 1).normalized(), Vec3(0, -0.02, 1).normalized(),
                                 Vec3(0.2, 0, 1).normalized(), Vec3(0, 0.02, 1).normalized()};
  std::vector<Tri> out;
  detail::triangulate_convex_cell({0, 1, 2, 3}, dir, out);
  const double best = smallest_angle(out, dir);
  const std::vector<Tri> other = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<Tri> split = {{0, 1, 3}, {1, 2, 3}};
  EXPECT_DOUBLE_EQ(best, std::max(smallest_angle(other, dir), smallest_angle(split, dir)));
  EXPECT_GT(best, smallest_angle(other, dir));
}

}  // namespace
}  // namespace mm
