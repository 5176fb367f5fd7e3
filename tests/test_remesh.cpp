#include "multimorph/compat/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "multimorph/core/validate.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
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

// The hose's equal-area map (α = 0.1) is anisotropic along the tube: grid triangles that straddle an
// input edge where the map's Jacobian jumps fold, however fine the grid. The repair unfolds nearly all
// of most of them, keeps the grid a valid spherical triangulation, keeps every vertex on the surface
// (the sample at its new direction) and moves no vertex further than its nearest grid neighbour.
TEST(Remesh, FoldRepairUnfoldsAThinTube) {
  const TriMesh hose = make_shape("hose", {.resolution = 12});
  const SphereMap map = sphere_map(hose, {.angle_weight = 0.1});
  const MappedSurface surface{&hose, &map.directions};
  const SphereLocator locator(hose.triangles, map.directions);
  const SphereGrid grid = ico_grid(5);
  std::vector<Vec3> directions = grid.directions;
  std::vector<Vec3> positions = sample_surface(surface, locator, directions);
  const auto folded = [&](const std::vector<Vec3>& p, const std::vector<Vec3>& d) {
    const std::vector<double> a = normal_agreement(hose, locator, grid.triangles, p, d);
    return static_cast<int>(std::count_if(a.begin(), a.end(), [](double c) { return c < kFoldCosine; }));
  };
  const int before = folded(positions, directions);
  ASSERT_GT(before, 50);  // the defect this repairs (about 1 % of the area)

  const FoldRepairReport r = repair_folds(surface, locator, grid.triangles, 0.0, directions, positions);
  EXPECT_EQ(r.folded_before, before);
  EXPECT_EQ(r.folded_after, folded(positions, directions));
  EXPECT_EQ(r.folded_after, static_cast<int>(r.still_folded.size()));
  EXPECT_LT(r.folded_after, before / 4);
  std::printf("hose on ico:5 at angle weight 0.1: %d folded faces, %d after the repair\n", before, r.folded_after);
  EXPECT_GT(r.moved, 0);
  EXPECT_TRUE(check_sphere_map(grid.triangles, directions).bijective());
  const std::vector<Vec3> resampled = sample_surface(surface, locator, directions);
  std::vector<double> nearest(directions.size(), 1e9);  // each grid vertex's nearest neighbour, as an angle
  for (const Tri& t : grid.triangles)
    for (int k = 0; k < 3; ++k) {
      const double a = std::acos(grid.directions[t[k]].dot(grid.directions[t[(k + 1) % 3]]));
      nearest[t[k]] = std::min(nearest[t[k]], a);
      nearest[t[(k + 1) % 3]] = std::min(nearest[t[(k + 1) % 3]], a);
    }
  for (size_t v = 0; v < directions.size(); ++v) {
    EXPECT_NEAR((resampled[v] - positions[v]).norm(), 0.0, 1e-12) << v;
    EXPECT_LE(std::acos(std::clamp(directions[v].dot(grid.directions[v]), -1.0, 1.0)), nearest[v] + 1e-12) << v;
  }
}

// Nothing to repair: nothing moves.
TEST(Remesh, FoldRepairLeavesAnUnfoldedRemeshAlone) {
  const Radial e = ellipsoid(4, {2, 1, 0.5});
  const SphereLocator locator(e.mesh.triangles, e.directions);
  const SphereGrid grid = ico_grid(4);
  std::vector<Vec3> directions = grid.directions;
  std::vector<Vec3> positions = sample_surface({&e.mesh, &e.directions}, locator, directions);
  const std::vector<Vec3> original = positions;
  const FoldRepairReport r = repair_folds({&e.mesh, &e.directions}, locator, grid.triangles, 0.0, directions, positions);
  EXPECT_EQ(r.folded_before, 0);
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(directions, grid.directions);
  EXPECT_EQ(positions, original);
}

}  // namespace
}  // namespace mm
