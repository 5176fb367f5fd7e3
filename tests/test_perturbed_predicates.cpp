// The overlay's perturbed predicates (compat/detail/perturbed_predicates.h) on exactly degenerate
// input: never zero, antisymmetric under a swap, invariant under a cyclic turn, transitive as an
// order, and equal to what a real rotation by a tiny angle about the perturbation axis gives.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>

#include "multimorph/compat/detail/perturbed_predicates.h"

namespace mm {
namespace {

using detail::Arc;
using detail::arc_normals_sign;
using detail::kPerturbationAxis;
using detail::perturbed_sign;

int sign(double x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }

// x turned about the perturbation axis by `angle` (a real rotation standing in for k·eps).
Vec3 turned(const Vec3& x, double angle) { return Eigen::AngleAxisd(angle, kPerturbationAxis) * x; }

struct Case {
  std::array<Vec3, 3> p;
  std::array<bool, 3> is_b;
};

// Exactly degenerate triples (det = 0 in exact arithmetic): three points on one great circle, a
// vertex shared by the two maps, a point on the other map's arc. (Points of one map never
// coincide and an edge's ends are never antipodal, so no case has those.)
std::vector<Case> degenerate_cases() {
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  const Vec3 xy = Vec3(1, 1, 0) / std::sqrt(2.0), xz = Vec3(3, 0, 4) / 5.0;
  std::vector<Case> cases;
  // As the overlay asks: p0, p1 of one map (an edge), p2 of the other (a point against it).
  for (const auto& p : {std::array<Vec3, 3>{x, y, xy}, std::array<Vec3, 3>{x, z, xz}, std::array<Vec3, 3>{x, y, x},
                        std::array<Vec3, 3>{x, y, y}, std::array<Vec3, 3>{y, z, -y}})
    for (const auto& b : {std::array<bool, 3>{false, false, true}, std::array<bool, 3>{true, true, false}})
      cases.push_back({p, b});
  return cases;
}

TEST(PerturbedSign, NeverZeroAntisymmetricAndCyclic) {
  for (const Case& c : degenerate_cases()) {
    ASSERT_EQ(c.p[0].dot(c.p[1].cross(c.p[2])), 0.0);  // exactly degenerate
    const int s = perturbed_sign(c.p, c.is_b);
    EXPECT_TRUE(s == 1 || s == -1);
    EXPECT_EQ(perturbed_sign({c.p[1], c.p[0], c.p[2]}, {c.is_b[1], c.is_b[0], c.is_b[2]}), -s);
    EXPECT_EQ(perturbed_sign({c.p[0], c.p[2], c.p[1]}, {c.is_b[0], c.is_b[2], c.is_b[1]}), -s);
    EXPECT_EQ(perturbed_sign({c.p[1], c.p[2], c.p[0]}, {c.is_b[1], c.is_b[2], c.is_b[0]}), s);
  }
}

TEST(PerturbedSign, IsWhatATinyRealRotationGives) {
  for (const Case& c : degenerate_cases()) {
    std::array<Vec3, 3> q = c.p;
    for (int i = 0; i < 3; ++i)
      if (c.is_b[i]) q[i] = turned(q[i], 1e-6);
    const double d = q[0].dot(q[1].cross(q[2]));
    ASSERT_GT(std::abs(d), 1e-14) << "the first-order term decides these cases";
    EXPECT_EQ(perturbed_sign(c.p, c.is_b), sign(d));
  }
}

// Arcs f, g, h of maps 1, 2, 3 through one point X of arc e (map 0): their crossings with e
// coincide exactly, and the perturbation orders them.
TEST(ArcOrder, CrossingsAtOnePointAreATotalOrderAsARealRotationGives) {
  const Arc e{Vec3::UnitX(), Vec3::UnitY()};  // the equator from +x to +y
  const Vec3 X = Vec3(1, 1, 0) / std::sqrt(2.0);
  const Vec3 up = Vec3::UnitZ();
  // Arcs from below to above the equator through X, leaning differently.
  const auto through_x = [&](const Vec3& lean) {
    const Vec3 n = X.cross(up + lean).normalized();  // the arc's plane contains X
    const Vec3 t = n.cross(X);                       // along the arc at X
    return Arc{(X - 0.3 * t).normalized(), (X + 0.3 * t).normalized()};
  };
  const std::array<Arc, 3> arcs{through_x(Vec3(0, 0, 0)), through_x(Vec3(0.5, -0.5, 0)), through_x(Vec3(-0.4, 0.4, 0))};
  const std::array<int, 3> map{1, 2, 3};
  std::atomic<int> degenerate = 0;
  int order[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) order[i][j] = arc_normals_sign(e, arcs[i], arcs[j], map[i], map[j], degenerate);
  EXPECT_GT(degenerate.load(), 0) << "the three arcs must meet e at one point";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) EXPECT_EQ(order[i][j], -order[j][i]) << i << " " << j;
  // Transitive: the number of arcs each one precedes is 0, 1 and 2 (no cycle).
  std::array<int, 3> before{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) before[i] += i != j && order[i][j] > 0;
  std::array<int, 3> sorted = before;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::array<int, 3>{0, 1, 2}));
  // A real rotation of each arc by its map's tiny angle gives the same signs.
  const auto normal = [](const Arc& a, double angle) { return turned(a[0], angle).cross(turned(a[1], angle)); };
  const Vec3 ne = e[0].cross(e[1]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        const double d = ne.dot(normal(arcs[i], 1e-6 * map[i]).cross(normal(arcs[j], 1e-6 * map[j])));
        EXPECT_EQ(order[i][j], sign(d)) << i << " " << j << " " << d;
      }
}

TEST(ArcOrder, ThreeCopiesOfOneArcAreStillOrdered) {
  // Three maps with the same edge: every plain determinant is zero up to the third order.
  const Arc e{Vec3(1, 0, 0), Vec3(0, 0.6, 0.8)};
  std::atomic<int> degenerate = 0;
  const int s = arc_normals_sign(e, e, e, 1, 2, degenerate);
  EXPECT_TRUE(s == 1 || s == -1);
  EXPECT_EQ(arc_normals_sign(e, e, e, 2, 1, degenerate), -s);
  EXPECT_EQ(degenerate.load(), 2);
}

}  // namespace
}  // namespace mm
