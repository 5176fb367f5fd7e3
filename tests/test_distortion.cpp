// Tests of param/distortion.h: the area and angle distortion measures of a spherical map.
#include "multimorph/param/distortion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <map>
#include <numeric>

#include "test_meshes.h"

namespace mm {
namespace {


//! Octahedron subdivided `level` times, vertices on the unit sphere.
TriMesh octasphere(int level) {
  TriMesh m = test::octahedron();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back((m.positions[a] + m.positions[b]).normalized());
      return mid[key] = m.num_vertices() - 1;
    };
    std::vector<Tri> next;
    for (const Tri& f : m.triangles) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    m.triangles = std::move(next);
  }
  return m;
}

TEST(SphereMapDistortion, IdentityOfASphereMeshIsNearlyDistortionFree) {
  const TriMesh m = octasphere(4);
  const SphereMapDistortion d = sphere_map_distortion(m, m.positions);
  EXPECT_EQ(d.skipped, 0);
  EXPECT_NEAR(d.mean_qc, 1.0, 1e-12);  // the chord triangle is the surface triangle
  EXPECT_NEAR(d.max_qc, 1.0, 1e-9);
  // Spherical vs flat areas differ only by the curvature of each (small) triangle.
  EXPECT_LT(d.mean_log_area_ratio, 0.02);
  EXPECT_GT(d.min_area_ratio, 0.95);
  EXPECT_LT(d.max_area_ratio, 1.05);
  EXPECT_GT(d.min_spherical_area, 0);
}

TEST(SphereMapDistortion, IsScaleInvariant) {
  const TriMesh m = octasphere(3);
  TriMesh big = m;
  for (Vec3& p : big.positions) p = 7.5 * p + Vec3(1, 2, 3);
  const SphereMapDistortion a = sphere_map_distortion(m, m.positions);
  const SphereMapDistortion b = sphere_map_distortion(big, m.positions);
  EXPECT_NEAR(a.mean_log_area_ratio, b.mean_log_area_ratio, 1e-12);
  EXPECT_NEAR(a.max_qc, b.max_qc, 1e-9);
}

TEST(SphereMapDistortion, StretchShowsInTheQuasiConformalRatio) {
  // The surface is the sphere stretched 3x along x; the map sends it back to the round sphere.
  const TriMesh round = octasphere(4);
  TriMesh stretched = round;
  for (Vec3& p : stretched.positions) p.x() *= 3;
  const SphereMapDistortion d = sphere_map_distortion(stretched, round.positions);
  EXPECT_GT(d.max_qc, 2.5);
  EXPECT_LE(d.max_qc, 3.0 + 1e-9);
  EXPECT_GT(d.mean_qc, 1.3);
  // Near the x poles the surface is flat-on (no stretch) while around the equator x it is 3x:
  // areas are far from proportional.
  EXPECT_GT(d.max_area_ratio / d.min_area_ratio, 2.0);
}

TEST(SphereMapDistortion, AreaRatiosAverageToOne) {
  TriMesh m = octasphere(3);
  for (Vec3& p : m.positions) p = Vec3(p.x() * 2, p.y(), p.z() * 0.5);
  const TriMesh round = octasphere(3);
  const std::vector<double> r = area_ratios(m, round.positions);
  ASSERT_EQ(r.size(), m.triangles.size());
  // Σ ratio_t (A_t / A) = Σ spherical area / 4π = 1 for a bijective map.
  double total = surface_area(m), sum = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Tri& t = m.triangles[f];
    const double a = 0.5 * (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
    sum += r[f] * a / total;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(SphereMapDistortion, DegenerateAndFlippedTrianglesAreLeftOut) {
  TriMesh m = octasphere(2);
  std::vector<Vec3> u = m.positions;
  // A zero-area surface triangle: put one vertex on its neighbour.
  const Tri t0 = m.triangles[0];
  m.positions[t0[0]] = m.positions[t0[1]];
  const SphereMapDistortion d = sphere_map_distortion(m, u);
  EXPECT_GT(d.skipped, 0);
  EXPECT_TRUE(std::isnan(area_ratios(m, u)[0]));
  // A folded map: a vertex moved across an edge gives negative spherical area.
  TriMesh n = octasphere(2);
  std::vector<Vec3> folded = n.positions;
  const Tri t1 = n.triangles[5];
  folded[t1[0]] = (1.3 * folded[t1[1]] - 0.3 * folded[t1[0]]).normalized();
  const SphereMapDistortion e = sphere_map_distortion(n, folded);
  EXPECT_LT(e.min_spherical_area, 0);
  EXPECT_GT(e.skipped, 0);
  EXPECT_TRUE(std::isfinite(e.mean_log_area_ratio));
}

TEST(SphereMapDistortion, EmptyMeshIsAllZero) {
  const SphereMapDistortion d = sphere_map_distortion(TriMesh{}, {});
  EXPECT_EQ(d.mean_log_area_ratio, 0);
  EXPECT_EQ(d.skipped, 0);
}

}  // namespace
}  // namespace mm
