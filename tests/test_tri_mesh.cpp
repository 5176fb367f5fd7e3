// TriMesh helpers.
#include <gtest/gtest.h>

#include "multimorph/core/tri_mesh.h"

namespace mm {
namespace {

TEST(FaceBarycentric, ReproducesPointsAndClampsOthers) {
  const TriMesh m{{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1, 0}}, {{0, 1, 2}, {0, 3, 3}}};
  const Vec3 inside = face_barycentric(m, 0, {0.5, 0.5, 0.25});  // above the face: its projection
  EXPECT_NEAR((inside - Vec3(0.5, 0.25, 0.25)).norm(), 0.0, 1e-15);
  const Vec3 outside = face_barycentric(m, 0, {-1, 1, 0});  // beyond edge 0-2: clamped onto it
  EXPECT_DOUBLE_EQ(outside[1], 0.0);
  EXPECT_DOUBLE_EQ(outside.sum(), 1.0);
  EXPECT_EQ(face_barycentric(m, 1, {1, 1, 0}), Vec3::Constant(1.0 / 3));  // degenerate face
}

}  // namespace
}  // namespace mm
