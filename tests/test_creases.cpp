#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "multimorph/compat/align.h"
#include "multimorph/compat/creases.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

namespace mm {
namespace {

// A built-in shape's map, an icosahedral grid, and snap_to_creases at 30° on the shape's remesh
// (`tolerance`: as a fraction of the shape's diagonal).
struct Snapped {
  Snapped(const std::string& shape, int resolution, int grid_level, double tolerance = 0.0)
      : mesh(make_shape(shape, {.resolution = resolution})),
        map(sphere_map(mesh)),
        surface{&mesh, &map.directions},
        locator(mesh.triangles, map.directions),
        grid(ico_grid(grid_level)),
        directions(grid.directions),
        positions(sample_surface(surface, locator, directions)),
        on_crease(snap_to_creases(surface, locator, grid.triangles, 30.0, tolerance * bounding_box(mesh).diagonal(),
                                  directions, positions, &report)) {}
  TriMesh mesh;
  SphereMap map;
  MappedSurface surface;
  SphereLocator locator;
  SphereGrid grid;
  std::vector<Vec3> directions, positions;
  CreaseSnapReport report;
  std::vector<char> on_crease;
};

// The cube: every vertex put on a crease lies on one of the cube's edges, the grid stays a valid
// spherical triangulation, and the remesh is resampled where the vertices moved.
TEST(Creases, SnappedVerticesLieOnSharpEdgesAndTheGridStaysValid) {
  const Snapped c("cube", 8, 4);
  EXPECT_EQ(c.report.creases, 1);  // twelve edges meeting at eight corners
  EXPECT_EQ(c.report.rejected_creases, 0);
  EXPECT_EQ(c.report.sharp_edges, 12 * 8);
  EXPECT_GT(c.report.snapped, 100);
  EXPECT_TRUE(check_sphere_map(c.grid.triangles, c.directions).bijective());
  const std::vector<Vec3> resampled = sample_surface(c.surface, c.locator, c.directions);
  int on_crease = 0;
  for (size_t v = 0; v < c.directions.size(); ++v) {
    EXPECT_NEAR((resampled[v] - c.positions[v]).norm(), 0.0, 1e-12);
    if (!c.on_crease[v]) {
      EXPECT_EQ(c.directions[v], c.grid.directions[v]);
      continue;
    }
    ++on_crease;
    // On the cube's surface that means: on one of its twelve edges (two coordinates at ±0.5).
    int at_half = 0;
    for (int k = 0; k < 3; ++k) at_half += std::abs(std::abs(c.positions[v][k]) - 0.5) < 1e-9;
    EXPECT_GE(at_half, 2) << v << ": " << c.positions[v].transpose();
  }
  EXPECT_EQ(on_crease, c.report.snapped);
}

// A smooth surface has no crease: nothing moves.
TEST(Creases, NothingMovesOnASmoothSurface) {
  const Snapped c("capsule", 24, 3);
  EXPECT_EQ(c.report.sharp_edges, 0);
  EXPECT_EQ(c.report.snapped, 0);
  EXPECT_EQ(c.directions, c.grid.directions);
}

// The largest distance between an input vertex and the remesh over it, as a fraction of the
// diagonal: what the faces' sample points can miss (a tip narrower than a face).
double vertex_deviation(const Snapped& c, const std::vector<Vec3>& directions, const std::vector<Vec3>& positions) {
  const std::vector<SphereLocation> where = SphereLocator(c.grid.triangles, directions).locate(c.map.directions);
  double worst = 0;
  for (size_t u = 0; u < where.size(); ++u) {
    const Tri& t = c.grid.triangles[where[u].face];
    const Vec3& w = where[u].bary;
    worst = std::max(
        worst, (w[0] * positions[t[0]] + w[1] * positions[t[1]] + w[2] * positions[t[2]] - c.mesh.positions[u]).norm());
  }
  return worst / bounding_box(c.mesh).diagonal();
}

// A crease kept takes no input vertex further from the remesh than the tolerance or where it was,
// unless the faces' mean distance halves (then half again is allowed): the bowling pin's neck on
// ico:3, where a crease followed with the faces' sample points alone took the remesh from 1.148 %
// to 1.228 % of the diagonal at one of the pin's vertices. (Over the built-in shapes on ico:3 and
// ico:4 the half again is used on the two cylinders with the sanitizers' build only: kept creases
// follow rounding.)
TEST(Creases, KeepTheInputsVerticesWithinTolerance) {
  constexpr double kTolerance = 0.003;
  const Snapped c("bowling_pin", 24, 3, kTolerance);
  const double before = vertex_deviation(c, c.grid.directions, sample_surface(c.surface, c.locator, c.grid.directions));
  EXPECT_GT(c.report.snapped, 0);
  EXPECT_LE(vertex_deviation(c, c.directions, c.positions), std::max(before, kTolerance) + 1e-12);
}

}  // namespace
}  // namespace mm
