// The adaptive grid refines where an input needs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mesh_quality.h"
#include "multimorph/compat/adaptive_grid.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
#include "radial_surfaces.h"
#include "support/ground_truth.h"

namespace mm {
namespace {

using test::ellipsoid;
using test::Radial;

TEST(AdaptiveGrid, RefinesWhereTheSurfaceIsCompressed) {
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
  for (const Tri& t : g.triangles) ASSERT_GT(g.directions[t[0]].dot(g.directions[t[1]].cross(g.directions[t[2]])), 0.0);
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

// Where the map squeezes a part (the inside of the G), the grid's triangles are split at their
// longest edge on the surface, not on the sphere: its remesh has fewer poorly shaped faces (the
// sphere's measure left 20.6 % of them below shape quality 0.3 here with 3451 grid vertices, the
// surface's 8.9 % with 5933).
TEST(AdaptiveGrid, TrianglesAreWellShapedOnTheSurface) {
  const TriMesh shape = make_shape("letter_g", {.resolution = 24});
  SphereMapOptions o;
  o.angle_weight = 10;
  const SphereMap map = sphere_map(shape, o);
  AdaptiveGridReport report;
  const SphereGrid g = adaptive_grid({{&shape, &map.directions}}, parse_grid_spec("adaptive:0.003,max=60000"), &report);
  EXPECT_TRUE(report.reached_tolerance) << "worst " << report.worst_error;
  const double share = test::share_below_quality(remesh({&shape, &map.directions}, g), 0.3);
  std::printf("%zu grid vertices, %.1f %% of the remesh's faces below shape quality 0.3\n", g.directions.size(),
              100 * share);
  EXPECT_LT(share, 0.14);
}

// Where a triangle's lengths on the surfaces do not explain its error, it splits on the sphere, and
// so does one in every few splits of a lineage: without those two rules the G and its decimated
// copy (each with its own map) refine for the 200 passes the grid may take, a few vertices a pass,
// at triangles that their splits on the surfaces never bring within tolerance.
TEST(AdaptiveGrid, EndsWhereTheSurfacesLengthsMissTheError) {
  const TriMesh g = make_shape("letter_g", {.resolution = 48});
  CompatOptions own_maps;
  own_maps.align = AlignMode::World;
  const CompatResult r =
      make_compatible({g, truth::decimated_copy(g, static_cast<int>(0.8 * g.num_vertices()))}, {"g", "copy"}, own_maps);
  EXPECT_TRUE(r.report.grid_reached_tolerance) << "worst " << r.report.grid_worst_error;
  EXPECT_LT(r.report.vertices, 14000) << "measured: 9126";
  std::printf("%d grid vertices\n", r.report.vertices);
}

// The hose's equal-area map (α = 0.1) is anisotropic along the tube: grid triangles that straddle an
// input edge where the map's Jacobian jumps fold, however fine the grid. The repair unfolds nearly all
// of most of them, keeps the grid a valid spherical triangulation, keeps every vertex on the surface
// (the sample at its new direction) and moves no vertex further than its nearest grid neighbour.
}  // namespace
}  // namespace mm
