#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/errors.h"
#include "multimorph/measure/distance.h"
#include "test_meshes.h"

namespace mm {
namespace {

TEST(Distance, ClosestPointOnTriangleRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closest_point_on_triangle({-1, -1, 0}, a, b, c), a);
  EXPECT_EQ(closest_point_on_triangle({2, -1, 0}, a, b, c), b);
  EXPECT_NEAR((closest_point_on_triangle({0.25, 0.25, 3}, a, b, c) - Vec3(0.25, 0.25, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((closest_point_on_triangle({1, 1, 0}, a, b, c) - Vec3(0.5, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((closest_point_on_triangle({0.5, -2, 1}, a, b, c) - Vec3(0.5, 0, 0)).norm(), 0, 1e-15);
  // Degenerate (collinear) triangle.
  EXPECT_NEAR((closest_point_on_triangle({0.5, 1, 0}, a, b, Vec3(2, 0, 0)) - Vec3(0.5, 0, 0)).norm(), 0, 1e-15);
}

TEST(Distance, IdenticalMeshesAreAtZero) {
  const TriMesh m = ico_grid(3).mesh();
  const SurfaceDistance d = surface_distance(m, m, {.face_samples = 20000});
  EXPECT_LT(d.hausdorff(), 1e-12);
  EXPECT_LT(d.rms(), 1e-12);
}

TEST(Distance, ScaledSphereIsAtTheScaleDifference) {
  const TriMesh a = ico_grid(3).mesh();
  TriMesh b = a;
  for (Vec3& p : b.positions) p *= 1.1;
  const SurfaceDistance d = surface_distance(a, b, {.face_samples = 20000});
  // Each vertex of b is 0.1 from a's vertex; face interiors of a are slightly closer to b.
  EXPECT_NEAR(d.b_to_a.max, 0.1, 1e-3 + 0.01);
  EXPECT_GT(d.hausdorff(), 0.09);
  EXPECT_LT(d.hausdorff(), 0.11);
  EXPECT_GT(d.rms(), 0.09);
}

TEST(Distance, MaximumInsideAFaceIsFound) {
  // A single spike vertex raised out of a flat-faced cube: vertex sampling of the cube finds
  // nothing (the cube's vertices lie on the spiked mesh), face sampling must.
  TriMesh flat = test::cube();
  TriMesh spiked = flat;
  // Subdivide the top face with a centre vertex, and raise it by 0.5.
  spiked.positions.push_back({0.5, 0.5, 1.5});
  const int c = spiked.num_vertices() - 1;
  spiked.triangles[2] = {4, 5, c};
  spiked.triangles[3] = {5, 6, c};
  spiked.triangles.push_back({6, 7, c});
  spiked.triangles.push_back({7, 4, c});
  const SurfaceDistance d = surface_distance(flat, spiked, {.face_samples = 50000});
  EXPECT_NEAR(d.b_to_a.max, 0.5, 1e-9);  // the spike's apex is a vertex of `spiked`
  EXPECT_GT(d.a_to_b.max, 0.05);         // points of flat's top face are far from the spike's sides
}

// A closest-point query's Embree device must not cap the process's threads (see the same test
// for SphereLocator).
TEST(Distance, AQueryLeavesEveryThreadToTheRestOfTheProcess) {
  const auto parallelism = [] {
    return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  };
  const size_t before = parallelism();
  const TriMesh mesh = test::icosphere(1);
  const ClosestPointQuery query(mesh);
  EXPECT_EQ(parallelism(), before);
}

TEST(Distance, BadInputThrows) { EXPECT_THROW((void)surface_distance(TriMesh{}, test::cube()), InvalidInput); }

}  // namespace
}  // namespace mm
