#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "multimorph/compat/align.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

// An asymmetric star-shaped blob, mapped radially (a bijective map).
struct Blob {
  TriMesh mesh;
  std::vector<Vec3> directions;
};
Blob egg() {
  const SphereGrid g = ico_grid(4);
  Blob b{g.mesh(), g.directions};
  for (Vec3& p : b.mesh.positions) {
    const double sx = p.x() > 0 ? 3.0 : 1.5;  // a fat end and a thin end
    const double sy = p.y() > 0 ? 1.2 : 0.9;
    p = Vec3(sx * p.x(), sy * p.y(), 0.5 * p.z());
  }
  return b;
}

int flips(const std::vector<Tri>& tris, const std::vector<Vec3>& d) {
  int n = 0;
  for (const Tri& t : tris) n += orientation_on_sphere(d[t[0]], d[t[1]], d[t[2]]) <= 0;
  return n;
}

TEST(Align, PrincipalFrameFollowsARotation) {
  const Blob b = egg();
  const Mat3 r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  TriMesh turned = b.mesh;
  for (Vec3& p : turned.positions) p = r * p + Vec3(5, -2, 1);
  const ShapeFrame f0 = principal_frame(b.mesh), f1 = principal_frame(turned);
  EXPECT_NEAR((f1.axes - f0.axes * r.transpose()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((f1.centroid - (r * f0.centroid + Vec3(5, -2, 1))).norm(), 0.0, 1e-9);
  EXPECT_NEAR(f0.axes.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(f0.axes.row(0).x()), 1.0, 1e-3);  // the long axis is (nearly) x
}

TEST(Align, RotatedCopyGetsTheSameAlignedMap) {
  const Blob b = egg();
  const Mat3 r = Eigen::AngleAxisd(2.0, Vec3(-1, 0.5, 2).normalized()).toRotationMatrix();
  TriMesh turned = b.mesh;
  for (Vec3& p : turned.positions) p = r * p;
  // An arbitrary initial rotation of the second map, as an independent parametrization gives.
  std::vector<Vec3> other = b.directions;
  const Mat3 q = Eigen::AngleAxisd(1.1, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  for (Vec3& d : other) d = q * d;
  const auto a0 = align_to_shape(b.mesh, b.directions, AlignFrame::Principal);
  const auto a1 = align_to_shape(turned, other, AlignFrame::Principal);
  double worst = 0;
  for (size_t v = 0; v < a0.size(); ++v) worst = std::max(worst, (a0[v] - a1[v]).norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(flips(b.mesh.triangles, a1), 0);
}

TEST(Align, KabschRecoversARotation) {
  const Mat3 r = Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  std::vector<Vec3> from = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}, to;
  for (const Vec3& p : from) to.push_back(r * p);
  EXPECT_NEAR((fit_rotation(from, to, {1, 1, 1, 1}) - r).norm(), 0.0, 1e-12);
}

TEST(Align, ThreeLandmarksAreHitExactlyAndTheMapStaysBijective) {
  const SphereGrid g = ico_grid(4);
  const std::vector<int> lm = {0, 5, 9};
  // Targets: the landmarks' directions moved by a modest non-rigid change.
  std::vector<Vec3> targets;
  for (int v : lm) targets.push_back((g.directions[v] + Vec3(0.15, -0.1, 0.05)).normalized());
  const LandmarkFit fit = fit_landmarks(g.mesh(), g.directions, lm, targets);
  EXPECT_TRUE(fit.exact) << fit.max_error;
  EXPECT_EQ(flips(g.triangles, fit.directions), 0);
  for (const Vec3& d : fit.directions) EXPECT_NEAR(d.norm(), 1.0, 1e-12);

  const LandmarkFit two = fit_landmarks(g.mesh(), g.directions, {1, 7}, {targets[0], targets[1]});
  EXPECT_TRUE(two.exact) << two.max_error;
  EXPECT_EQ(flips(g.triangles, two.directions), 0);
}

TEST(Align, ManyLandmarksTurnedTogetherAreMetByTheRotation) {
  const SphereGrid g = ico_grid(3);
  const Mat3 r = Eigen::AngleAxisd(0.9, Vec3(0.2, 1, -0.4).normalized()).toRotationMatrix();
  std::vector<int> lm = {0, 3, 11, 40, 77};
  std::vector<Vec3> targets;
  for (int v : lm) targets.push_back(r * g.directions[v]);
  const LandmarkFit fit = fit_landmarks(g.mesh(), g.directions, lm, targets);
  EXPECT_TRUE(fit.exact);
  EXPECT_LT(fit.max_distortion, 1 + 1e-6);  // the rotation did it all: the warp had nothing left to do
  EXPECT_THROW((void)fit_landmarks(g.mesh(), g.directions, {999999}, {Vec3(1, 0, 0)}), std::exception);
}

// A map that corresponds already (registered) and misses its landmarks a little, each its own way:
// from LandmarkStart::AsIs only the landmarks' surroundings move; a rotation fitted to the misses
// (LandmarkStart::Align) would turn the whole map with them.
TEST(Align, AMapThatCorrespondsAlreadyMovesOnlyNearItsLandmarks) {
  const SphereGrid g = ico_grid(4);
  const std::vector<int> lm = {0, 5, 9, 40, 77, 120};
  std::vector<Vec3> targets;
  for (size_t k = 0; k < lm.size(); ++k) {
    const Vec3 d = g.directions[lm[k]];
    const Vec3 axis = Eigen::AngleAxisd(1.0 + k, d) * d.unitOrthogonal();
    targets.push_back(Eigen::AngleAxisd(0.03, axis) * d);
  }
  const auto far_moved = [&](const LandmarkFit& fit) {
    double most = 0;
    for (size_t x = 0; x < g.directions.size(); ++x) {
      double nearest = -1;
      for (int v : lm) nearest = std::max(nearest, g.directions[x].dot(g.directions[v]));
      if (nearest < std::cos(0.8)) most = std::max(most, (fit.directions[x] - g.directions[x]).norm());
    }
    return most;
  };
  const LandmarkFit as_is = fit_landmarks(g.mesh(), g.directions, lm, targets, LandmarkStart::AsIs);
  EXPECT_TRUE(as_is.exact) << as_is.max_error;
  EXPECT_EQ(flips(g.triangles, as_is.directions), 0);
  EXPECT_LT(far_moved(as_is), 1e-12);
  const LandmarkFit aligned = fit_landmarks(g.mesh(), g.directions, lm, targets, LandmarkStart::Align);
  EXPECT_TRUE(aligned.exact);
  EXPECT_GT(far_moved(aligned), 1e-3);
}

}  // namespace
}  // namespace mm
