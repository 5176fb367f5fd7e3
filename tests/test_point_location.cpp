#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "multimorph/compat/point_location.h"
#include "multimorph/compat/sphere_grid.h"

namespace mm {
namespace {

// The located triangle's barycentric combination points along the query direction.
void expect_consistent(const SphereGrid& g, const SphereLocation& loc, const Vec3& d) {
  ASSERT_GE(loc.face, 0);
  const Tri& t = g.triangles[loc.face];
  EXPECT_GE(loc.bary.minCoeff(), 0.0);
  EXPECT_NEAR(loc.bary.sum(), 1.0, 1e-12);
  const Vec3 p = loc.bary[0] * g.directions[t[0]] + loc.bary[1] * g.directions[t[1]] + loc.bary[2] * g.directions[t[2]];
  EXPECT_NEAR((p.normalized() - d.normalized()).norm(), 0.0, 1e-9);
}

TEST(PointLocation, RandomDirectionsOnAnIcosphere) {
  const SphereGrid g = ico_grid(4);
  const SphereLocator locator(g.triangles, g.directions);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  std::vector<Vec3> queries;
  for (int i = 0; i < 20000; ++i) queries.push_back(Vec3(n01(rng), n01(rng), n01(rng)));
  const auto locs = locator.locate(queries);
  for (size_t i = 0; i < queries.size(); ++i) expect_consistent(g, locs[i], queries[i]);
}

// A locator's Embree device must not cap the process's threads (Embree's "threads=N" with TBB
// tasking is a process-wide tbb::global_control: every parallel loop ran on one core while one
// existed).
TEST(PointLocation, LeavesEveryThreadToTheRestOfTheProcess) {
  const auto parallelism = [] {
    return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  };
  const size_t before = parallelism();
  const SphereGrid g = ico_grid(2);
  const SphereLocator locator(g.triangles, g.directions);
  EXPECT_EQ(parallelism(), before);
}

TEST(PointLocation, VerticesAndEdgeMidpointsAreLocated) {
  const SphereGrid g = uv_grid(40, 20);  // long thin triangles near the poles
  const SphereLocator locator(g.triangles, g.directions);
  for (const Vec3& d : g.directions) expect_consistent(g, locator.locate(d), d);
  for (const Tri& t : g.triangles) {
    const Vec3 mid = g.directions[t[0]] + g.directions[t[1]];
    expect_consistent(g, locator.locate(mid), mid);
  }
}

TEST(PointLocation, TinyTrianglesBelowFloatPrecision) {
  // A UV grid with its latitudes remapped by theta -> pi (theta/pi)^8: still a valid sphere
  // triangulation, but the rings near the north pole are ~1e-10 apart, far below the single
  // precision Embree works in. The double-precision walk must find the right triangle.
  SphereGrid g = uv_grid(16, 20);
  for (Vec3& d : g.directions) {
    const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0));
    const double phi = std::atan2(d.y(), d.x());
    const double t = M_PI * std::pow(theta / M_PI, 8.0);
    d = Vec3(std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t));
  }
  const SphereLocator locator(g.triangles, g.directions);
  int tiny = 0;
  for (size_t f = 0; f < g.triangles.size(); ++f) {
    const Tri& t = g.triangles[f];
    const Vec3 c = (g.directions[t[0]] + g.directions[t[1]] + g.directions[t[2]]) / 3.0;
    if ((g.directions[t[0]] - g.directions[t[1]]).norm() < 1e-7) ++tiny;
    EXPECT_EQ(locator.locate(c).face, static_cast<int>(f));
  }
  EXPECT_GT(tiny, 16);
}

}  // namespace
}  // namespace mm
