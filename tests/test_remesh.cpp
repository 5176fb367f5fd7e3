#include "multimorph/compat/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"

namespace mm {
namespace {

// A star-shaped surface mapped radially: r(d) = radii scaled per axis (an ellipsoid).
struct Radial {
  TriMesh mesh;
  std::vector<Vec3> directions;
};
Radial ellipsoid(int level, const Vec3& radii) {
  const SphereGrid g = ico_grid(level);
  Radial r{g.mesh(), g.directions};
  for (Vec3& p : r.mesh.positions) p = p.cwiseProduct(radii);
  return r;
}

TEST(Remesh, OwnMapAsGridReproducesTheInput) {
  const Radial e = ellipsoid(3, {2, 1, 0.5});
  const SphereGrid grid{"own", e.directions, e.mesh.triangles};
  const TriMesh out = remesh({&e.mesh, &e.directions}, grid);
  ASSERT_EQ(out.num_vertices(), e.mesh.num_vertices());
  for (int v = 0; v < out.num_vertices(); ++v) EXPECT_NEAR((out.positions[v] - e.mesh.positions[v]).norm(), 0.0, 1e-12);
  EXPECT_EQ(out.triangles, e.mesh.triangles);
}

TEST(Remesh, SphereOnUvGridIsWithinChordError) {
  const Radial s = ellipsoid(5, {1, 1, 1});
  const TriMesh out = remesh({&s.mesh, &s.directions}, uv_grid(50, 50));
  EXPECT_TRUE(analyze(out).morphable());
  for (const Vec3& p : out.positions) {
    EXPECT_LE(p.norm(), 1.0 + 1e-12);
    EXPECT_GE(p.norm(), 0.999);  // the input's own chord error at ico:5
  }
}

TEST(Remesh, AdaptiveGridRefinesWhereTheSurfaceIsCompressed) {
  // A long ellipsoid whose map squeezes the upper half into a tiny polar cap (latitude warped by
  // theta -> pi (theta/pi)^3, still bijective): what area distortion does to an elongated shape.
  Radial e = ellipsoid(6, {0.5, 0.5, 10});
  for (Vec3& d : e.directions) {
    const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0)), phi = std::atan2(d.y(), d.x());
    const double t = M_PI * std::pow(theta / M_PI, 3.0);
    d = Vec3(std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t));
  }
  GridSpec spec = parse_grid_spec("adaptive:0.002,max=60000");
  spec.start_level = 2;
  AdaptiveGridReport report;
  const SphereGrid g = adaptive_grid({{&e.mesh, &e.directions}}, spec, &report);
  EXPECT_TRUE(analyze(g.mesh()).morphable());
  for (const Tri& t : g.triangles)
    ASSERT_GT(g.directions[t[0]].dot(g.directions[t[1]].cross(g.directions[t[2]])), 0.0);
  EXPECT_LE(static_cast<int>(g.directions.size()), 60000 + 60000 / 2);
  EXPECT_TRUE(report.reached_tolerance) << "worst " << report.worst_error;

  // A uniform grid with at least as many vertices does worse.
  int level = 0;
  while (10 * (1 << (2 * level)) + 2 < static_cast<int>(g.directions.size())) ++level;
  const TriMesh adaptive = remesh({&e.mesh, &e.directions}, g);
  const TriMesh uniform = remesh({&e.mesh, &e.directions}, ico_grid(level));
  const double diag = bounding_box(e.mesh).diagonal();
  const double err_adaptive = surface_distance(adaptive, e.mesh, {.face_samples = 50000}).hausdorff() / diag;
  const double err_uniform = surface_distance(uniform, e.mesh, {.face_samples = 50000}).hausdorff() / diag;
  EXPECT_LT(err_adaptive, 0.5 * err_uniform) << g.directions.size() << " vertices vs ico:" << level;
  EXPECT_LT(err_adaptive, 0.005);
}

}  // namespace
}  // namespace mm
