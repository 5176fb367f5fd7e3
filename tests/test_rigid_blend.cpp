// Rotation-aware blending (blend/rigid_blend.h) against the shapes it should give: a tube and its
// copies turned or bent, where the straight-line blend shrinks (REFERENCE §13's closed forms).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "multimorph/blend/rigid_blend.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "rigid_shapes.h"

namespace mm {
namespace {

using namespace mm::test;  // tube, turned, bent, knight, set_of

// RMS distance of corresponding vertices after the best rigid motion of `a` onto `b`.
double rigid_rms(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  Eigen::Matrix3Xd A(3, a.size()), B(3, b.size());
  for (size_t i = 0; i < a.size(); ++i) A.col(i) = a[i], B.col(i) = b[i];
  const Eigen::Matrix4d T = Eigen::umeyama(A, B, false);
  const Eigen::Matrix3Xd moved = (T.topLeftCorner<3, 3>() * A).colwise() + T.topRightCorner<3, 1>();
  return std::sqrt((moved - B).colwise().squaredNorm().mean());
}

int flipped_triangles(const TriMesh& result, const TriMesh& expected) {
  int flipped = 0;
  for (const Tri& t : result.triangles) {
    const auto& p = result.positions;
    const auto& q = expected.positions;
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const Vec3 m = (q[t[1]] - q[t[0]]).cross(q[t[2]] - q[t[0]]);
    flipped += n.dot(m) <= 0;
  }
  return flipped;
}

struct HalfWay {
  double volume_ratio, rms_of_length;
  int flipped;
};

// The rigid blend of `set` at `weights` against `expected`.
HalfWay measure(const CompatibleSet& set, const std::vector<double>& weights, const TriMesh& expected,
                BlendOptions options = {}) {
  const RigidBlender blender(set, options.base);
  const TriMesh result{blender.positions(weights, options), set.triangles};
  return {signed_volume(result) / signed_volume(set.mesh(0)), rigid_rms(result.positions, expected.positions) / kLength,
          flipped_triangles(result, expected)};
}

TEST(RigidBlend, OneHotWeightsReproduceEveryInput) {
  const TriMesh t = tube();
  const CompatibleSet set = set_of({t, turned(t, 150), bent(t, 120)});
  const double diag = bounding_box(t).diagonal();
  for (int base : {0, 2}) {
    const RigidBlender blender(set, base);
    for (int k = 0; k < 3; ++k) {
      std::vector<double> w(3, 0.0);
      w[k] = 1;
      const std::vector<Vec3> p = blender.positions(w, {.base = base});
      double worst = 0;
      for (int v = 0; v < set.num_vertices(); ++v) worst = std::max(worst, (p[v] - set.shapes[k][v]).norm());
      EXPECT_LT(worst, 1e-6 * diag) << "base " << base << " object " << k;
    }
  }
}

// A triangle an object collapses has no rotation: its whole in-plane map, not symmetric, is
// blended as is, and one-hot weights must still give the collapsed shape back.
TEST(RigidBlend, OneHotWeightsReproduceAnInputWithCollapsedTriangles) {
  const TriMesh t = tube();
  TriMesh squashed = turned(t, 40);
  for (size_t v = 0; v < t.positions.size(); ++v)
    if (t.positions[v].x() > 0.5)
      squashed.positions[v] = Eigen::AngleAxisd(40 * kPi / 180, Vec3::UnitZ()) * Vec3(t.positions[v].x(), 0, 0);
  int collapsed = 0;
  for (const Tri& f : t.triangles) {
    const auto& p = squashed.positions;
    collapsed += (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]).norm() < 1e-12;
  }
  ASSERT_GT(collapsed, 100);
  const CompatibleSet set = set_of({t, squashed});
  const RigidBlender blender(set);
  const std::vector<Vec3> p = blender.positions(std::vector<double>{0, 1});
  double worst = 0;
  for (int v = 0; v < set.num_vertices(); ++v) worst = std::max(worst, (p[v] - squashed.positions[v]).norm());
  EXPECT_LT(worst, 1e-6 * bounding_box(t).diagonal());
}

TEST(RigidBlend, TurnedCopiesMeetAtTheHalfTurn) {
  const TriMesh t = tube();
  for (double degrees : {90.0, 160.0, 170.0, 179.0}) {
    const CompatibleSet set = set_of({t, turned(t, degrees)});
    const HalfWay h = measure(set, {0, 0.5}, turned(t, degrees / 2));
    EXPECT_GT(h.volume_ratio, 0.99) << degrees;
    EXPECT_LT(h.rms_of_length, 0.01) << degrees;
    EXPECT_EQ(h.flipped, 0) << degrees;
    // The straight-line blend's yardstick: cos²(θ/2) of the volume (REFERENCE §13).
    const double linear = signed_volume(blend(set, std::vector<double>{0, 0.5})) / signed_volume(t);
    EXPECT_NEAR(linear, std::pow(std::cos(degrees * kPi / 360), 2), 0.02) << degrees;
  }
}

TEST(RigidBlend, ThreeTurnsAtAThirdEachAreTheMiddleTurn) {
  const TriMesh t = tube();
  const CompatibleSet set = set_of({t, turned(t, 60), turned(t, 120)});
  const HalfWay h = measure(set, {1, 1, 1}, turned(t, 60), {.mode = BlendMode::average});
  EXPECT_GT(h.volume_ratio, 0.99);
  EXPECT_LT(h.rms_of_length, 0.01);
  EXPECT_EQ(h.flipped, 0);
}

TEST(RigidBlend, BentTubesMeetAtTheHalfBend) {
  const TriMesh t = tube();
  for (double degrees : {90.0, 180.0}) {
    const CompatibleSet set = set_of({t, bent(t, degrees)});
    const HalfWay h = measure(set, {0, 0.5}, bent(t, degrees / 2));
    EXPECT_GT(h.volume_ratio, 0.97) << degrees;
    EXPECT_LT(h.rms_of_length, 0.01) << degrees;
    EXPECT_EQ(h.flipped, 0) << degrees;
  }
}

// A turn past 180° along a twisted bar: each triangle's own rotation is at most 180°, but the
// angles chosen to agree across neighbours keep the far end turning the long way, unflipped.
TEST(RigidBlend, ATwistPastAHalfTurnStaysWhole) {
  const TriMesh t = tube(61, 16);
  TriMesh twisted = t;
  const double total = 270 * kPi / 180;
  for (Vec3& p : twisted.positions) p = Eigen::AngleAxisd(total * (p.x() / kLength + 0.5), Vec3::UnitX()) * p;
  TriMesh half = t;
  for (Vec3& p : half.positions) p = Eigen::AngleAxisd(total / 2 * (p.x() / kLength + 0.5), Vec3::UnitX()) * p;
  const CompatibleSet set = set_of({t, twisted});
  const HalfWay h = measure(set, {0, 0.5}, half);
  EXPECT_GT(h.volume_ratio, 0.97);
  EXPECT_LT(h.rms_of_length, 0.01);
  EXPECT_EQ(h.flipped, 0);
}

// The knight whose head turns 90°: half way the straight lines squash the head; an in-between
// at 45° (3ds Max's progressive morph) makes the half-way shape the 45° knight exactly, and the
// rigid blend turns the head without one.
TEST(RigidBlend, TheKnightsHeadTurnsWithAnInbetweenOrRigidly) {
  const TriMesh t = tube();
  const TriMesh quarter = knight(t, 90), eighth = knight(t, 45);
  const CompatibleSet set = set_of({t, quarter, eighth});
  const BlendOptions with_inbetween{.inbetweens = {{.target = 1, .object = 2, .weight = 0.5}}};
  const double rms_linear = rigid_rms(blend(set, std::vector<double>{0, 0.5, 0}).positions, eighth.positions) / kLength;
  const double rms_inbetween =
      rigid_rms(blend(set, std::vector<double>{0, 0.5, 0}, with_inbetween).positions, eighth.positions) / kLength;
  EXPECT_GT(rms_linear, 0.02);      // the head's chord: about 1/4 of a head's length short of its arc
  EXPECT_LT(rms_inbetween, 1e-12);  // the in-between itself
  // A quarter of the way: the straight line to the in-between, much nearer the 22.5° knight.
  const double quarter_linear =
      rigid_rms(blend(set, std::vector<double>{0, 0.25, 0}).positions, knight(t, 22.5).positions) / kLength;
  const double quarter_inbetween =
      rigid_rms(blend(set, std::vector<double>{0, 0.25, 0}, with_inbetween).positions, knight(t, 22.5).positions) /
      kLength;
  EXPECT_LT(quarter_inbetween, 0.5 * quarter_linear);
  const HalfWay h = measure(set_of({t, quarter}), {0, 0.5}, eighth);
  EXPECT_GT(h.volume_ratio, 0.99);
  EXPECT_LT(h.rms_of_length, 0.01);
  EXPECT_EQ(h.flipped, 0);
  const double linear_volume = signed_volume(blend(set, std::vector<double>{0, 0.5, 0})) / signed_volume(t);
  std::printf(
      "knight half way: linear volume %.4f, RMS %.3f %%; in-between RMS %.1e %%; rigid volume %.4f, RMS %.3f "
      "%%; a quarter: linear %.3f %%, in-between %.3f %%\n",
      linear_volume, 100 * rms_linear, 100 * rms_inbetween, h.volume_ratio, 100 * h.rms_of_length, 100 * quarter_linear,
      100 * quarter_inbetween);
}

TEST(RigidBlend, BadCallsAreRefused) {
  const TriMesh t = tube(5, 6);
  const CompatibleSet set = set_of({t, turned(t, 30)});
  EXPECT_THROW(RigidBlender(set, 2), InvalidInput);
  const RigidBlender blender(set);
  EXPECT_THROW((void)blender.positions(std::vector<double>{1}), InvalidInput);
  EXPECT_THROW((void)blender.positions(std::vector<double>{0, 1}, {.base = 1}), InvalidInput);
  EXPECT_THROW(
      (void)blender.positions(
          std::vector<double>{1, 1},
          {.mode = BlendMode::average, .base = 0, .masks = {{}, std::vector<double>(set.num_vertices(), 1.0)}}),
      InvalidInput);
  EXPECT_THROW((void)blender.positions(std::vector<double>{-1, 1}, {.mode = BlendMode::average}), InvalidInput);
}

}  // namespace
}  // namespace mm
