// Fold repair: folded remesh faces unfolded within their grid rings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "multimorph/compat/fold_repair.h"
#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
#include "radial_surfaces.h"

namespace mm {
namespace {

using test::ellipsoid;
using test::Radial;

TEST(FoldRepair, UnfoldsAThinTube) {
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
TEST(FoldRepair, LeavesAnUnfoldedRemeshAlone) {
  const Radial e = ellipsoid(4, {2, 1, 0.5});
  const SphereLocator locator(e.mesh.triangles, e.directions);
  const SphereGrid grid = ico_grid(4);
  std::vector<Vec3> directions = grid.directions;
  std::vector<Vec3> positions = sample_surface({&e.mesh, &e.directions}, locator, directions);
  const std::vector<Vec3> original = positions;
  const FoldRepairReport r =
      repair_folds({&e.mesh, &e.directions}, locator, grid.triangles, 0.0, directions, positions);
  EXPECT_EQ(r.folded_before, 0);
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(directions, grid.directions);
  EXPECT_EQ(positions, original);
}

}  // namespace
}  // namespace mm
