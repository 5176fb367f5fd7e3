#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "multimorph/correspond/surface_fit.h"
#include "multimorph/measure/distance.h"
#include "multimorph/shapes/shapes.h"
#include "support/ground_truth.h"

namespace mm {
namespace {

// The fit's target-to-source term (SurfaceFitOptions::symmetric_from) makes the fitted source cover
// the whole target: on a bent G, fitted from its unbent shape, the farthest target point from the
// fitted surface is nearer with it than with closest points from the source alone.
TEST(SurfaceFit, TheTargetToSourceTermCoversTheTarget) {
  const TriMesh g = make_shape("letter_g", {.resolution = 20});
  const truth::Deformation bend = truth::bend(g, 60);
  const TriMesh copy = truth::isotropic_copy(truth::deformed(g, bend), 0.015);
  const ClosestPointQuery on_copy(copy);
  const double diag = bounding_box(copy).diagonal();
  auto uncovered = [&](double symmetric_from) {
    const TriMesh fitted{fit_surface(g, g.positions, copy, on_copy, nullptr, {.symmetric_from = symmetric_from}),
                         g.triangles};
    return surface_distance(copy, fitted).a_to_b.max / diag;
  };
  const double both = uncovered(1), one_way = uncovered(std::numeric_limits<double>::infinity());
  std::printf("bent G, farthest target point from the fit: %.3f %% with the term, %.3f %% without\n", 100 * both,
              100 * one_way);
  EXPECT_LT(both, 0.7 * one_way);  // measured 0.41x
}

}  // namespace
}  // namespace mm
