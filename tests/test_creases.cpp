#include "multimorph/compat/creases.h"

#include <gtest/gtest.h>

#include <cmath>

#include "multimorph/compat/align.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/topology.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"

namespace mm {
namespace {

// The cube's map and an icosahedral grid: every vertex put on a crease lies on the arc of one of the
// cube's sharp edges, the grid stays a valid spherical triangulation, and the remesh is resampled
// where the vertices moved.
TEST(Creases, SnappedVerticesLieOnSharpEdgesAndTheGridStaysValid) {
  const TriMesh cube = make_shape("cube", {.resolution = 8});
  const SphereMap map = sphere_map(cube);
  const MappedSurface surface{&cube, &map.directions};
  const SphereLocator locator(cube.triangles, map.directions);
  const SphereGrid grid = ico_grid(4);
  std::vector<Vec3> directions = grid.directions;
  std::vector<Vec3> positions = sample_surface(surface, locator, directions);
  CreaseSnapReport r;
  const std::vector<char> snapped = snap_to_creases(surface, locator, grid.triangles, 30.0, 0.0, directions, positions, &r);
  EXPECT_EQ(r.creases, 1);  // twelve edges meeting at eight corners
  EXPECT_EQ(r.rejected_creases, 0);
  EXPECT_EQ(r.sharp_edges, 12 * 8);
  EXPECT_GT(r.snapped, 100);
  EXPECT_TRUE(check_sphere_map(grid.triangles, directions).bijective());

  const MeshTopology topo = build_topology(cube);
  const std::vector<Vec3> normals = face_normals(cube);
  const std::vector<Vec3> resampled = sample_surface(surface, locator, directions);
  int on_crease = 0;
  for (size_t v = 0; v < directions.size(); ++v) {
    EXPECT_NEAR((resampled[v] - positions[v]).norm(), 0.0, 1e-12);
    if (!snapped[v]) {
      EXPECT_EQ(directions[v], grid.directions[v]);
      continue;
    }
    ++on_crease;
    // On the cube's surface that means: on one of its twelve edges (two coordinates at ±0.5).
    int at_half = 0;
    for (int k = 0; k < 3; ++k) at_half += std::abs(std::abs(positions[v][k]) - 0.5) < 1e-9;
    EXPECT_GE(at_half, 2) << v << ": " << positions[v].transpose();
  }
  EXPECT_EQ(on_crease, r.snapped);
}

// A smooth surface has no crease: nothing moves.
TEST(Creases, NothingMovesOnASmoothSurface) {
  const TriMesh capsule = make_shape("capsule", {.resolution = 24});
  const SphereMap map = sphere_map(capsule);
  const MappedSurface surface{&capsule, &map.directions};
  const SphereLocator locator(capsule.triangles, map.directions);
  const SphereGrid grid = ico_grid(3);
  std::vector<Vec3> directions = grid.directions;
  std::vector<Vec3> positions = sample_surface(surface, locator, directions);
  CreaseSnapReport r;
  (void)snap_to_creases(surface, locator, grid.triangles, 30.0, 0.0, directions, positions, &r);
  EXPECT_EQ(r.sharp_edges, 0);
  EXPECT_EQ(r.snapped, 0);
  EXPECT_EQ(directions, grid.directions);
}

}  // namespace
}  // namespace mm
