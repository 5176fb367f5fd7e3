// The exact sign of det[a, b, c] (core/sphere_predicates.h): its floating-point filter must hand
// every case it cannot decide to the exact predicate, whatever the vectors' scale.
#include <gtest/gtest.h>

#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

TEST(OrientationOnSphere, SignsOfClearAndCoplanarTriples) {
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  EXPECT_EQ(orientation_on_sphere(x, y, z), 1);
  EXPECT_EQ(orientation_on_sphere(y, x, z), -1);
  EXPECT_EQ(orientation_on_sphere(x, y, Vec3(1, 1, 0)), 0);
  EXPECT_EQ(orientation_on_sphere(x, x, y), 0);
}

// Determinants far below the filter's bound, or at scales where the bound underflows or
// overflows: decided exactly, never by the rounded determinant or its square.
TEST(OrientationOnSphere, TinyDeterminantsAndExtremeScalesAreExact) {
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY();
  for (double h : {1e-17, 1e-160, 1e-300}) {
    EXPECT_EQ(orientation_on_sphere(x, y, Vec3(1, 1, h)), 1) << h;
    EXPECT_EQ(orientation_on_sphere(x, y, Vec3(1, 1, -h)), -1) << h;
  }
  for (double s : {1e-110, 1e110, 1e200}) {
    EXPECT_EQ(orientation_on_sphere(s * x, s * y, s * Vec3(0.5, 0.5, 1)), 1) << s;
    EXPECT_EQ(orientation_on_sphere(s * y, s * x, s * Vec3(0.5, 0.5, 1)), -1) << s;
    EXPECT_EQ(orientation_on_sphere(s * x, s * y, s * Vec3(2, 3, 0)), 0) << s;
  }
}

}  // namespace
}  // namespace mm
