#include "multimorph/compat/creases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "multimorph/compat/align.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

namespace mm {
namespace {

// A built-in shape's map, an icosahedral grid, and snap_to_creases at 30° on the shape's remesh.
struct Snapped {
  Snapped(const std::string& shape, int resolution, int grid_level)
      : mesh(make_shape(shape, {.resolution = resolution})), map(sphere_map(mesh)), surface{&mesh, &map.directions},
        locator(mesh.triangles, map.directions), grid(ico_grid(grid_level)), directions(grid.directions),
        positions(sample_surface(surface, locator, directions)),
        on_crease(snap_to_creases(surface, locator, grid.triangles, 30.0, 0.0, directions, positions, &report)) {}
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

}  // namespace
}  // namespace mm
