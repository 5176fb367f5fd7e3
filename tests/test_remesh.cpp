// Remeshing on a grid: the surface sampled at grid directions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "multimorph/compat/remesh.h"
#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
#include "radial_surfaces.h"

namespace mm {
namespace {

using test::ellipsoid;
using test::Radial;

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

}  // namespace
}  // namespace mm
