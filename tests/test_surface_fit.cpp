#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "multimorph/core/errors.h"
#include "multimorph/correspond/surface_fit.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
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
  EXPECT_LT(both, 0.7 * one_way);  // measured 0.36x
}

// The fit's placed vertices against the truth: |fit_i - d(x_i)|, mean as a fraction of the diagonal.
double fit_error(const TriMesh& source, const TriMesh& target, const truth::Deformation& d, const SurfaceFitOptions& o,
                 const CoarseSource* coarse = nullptr) {
  const ClosestPointQuery on_target(target);
  const std::vector<Vec3> fitted = fit_surface(source, source.positions, target, on_target, nullptr, o, coarse);
  double sum = 0;
  for (size_t v = 0; v < fitted.size(); ++v) sum += (fitted[v] - d.forward(source.positions[v])).norm();
  return sum / static_cast<double>(fitted.size()) / bounding_box(source).diagonal();
}

// CGAL's dino and a copy of it bent by 60° and re-triangulated (nothing without CGAL's data).
struct BentDino {
  TriMesh dino;
  truth::Deformation bend;
  TriMesh copy;
};
std::optional<BentDino> bent_dino() {
  const std::filesystem::path file = std::filesystem::path(MM_CGAL_DATA_DIR) / "dino.off";
  if (!std::filesystem::exists(file)) return std::nullopt;
  BentDino b{read_mesh(file), {}, {}};
  b.bend = truth::bend(b.dino, 60);
  b.copy = truth::isotropic_copy(truth::deformed(b.dino, b.bend), 0.012);
  return b;
}

// Stiff stages first, in small steps (SurfaceFitOptions::stages): CGAL's dino fitted onto a copy
// bent by 60° and re-triangulated, from where it stands. Letting the stiffness go in bigger steps
// from a weaker start lets the parts settle on the nearest surface before the whole has turned.
// (The same on the camel, bent and twisted: 2.61 / 1.61 % against 3.34 / 1.86 %; the man: 2.39 /
// 1.17 % against 2.88 / 1.48 %.)
TEST(SurfaceFit, StiffStagesFirstFollowABend) {
  const std::optional<BentDino> bent = bent_dino();
  if (!bent) GTEST_SKIP() << "no CGAL data mesh dino.off";
  const TriMesh &dino = bent->dino, &copy = bent->copy;
  const truth::Deformation& bend = bent->bend;
  const double fine = fit_error(dino, copy, bend, {});
  const double coarse = fit_error(dino, copy, bend, {.stages = {0.01, 0.05, 0.2, 1, 5, 20}});
  std::printf("bent dino, fit's error: %.3f %% (stages {0.01, 0.05, ..., 20}: %.3f %%)\n", 100 * fine, 100 * coarse);
  EXPECT_LT(fine, 0.75 * coarse);  // measured 0.93 / 1.63 %
}

// The stiff stages on a copy simplified to a quarter of the vertices (coarse_source), the last
// ones on the source, started from the coarse fit carried to every vertex: as good as every stage
// at full resolution.
TEST(SurfaceFit, StiffStagesOnACoarseCopyFitAsWell) {
  const std::optional<BentDino> bent = bent_dino();
  if (!bent) GTEST_SKIP() << "no CGAL data mesh dino.off";
  const TriMesh &dino = bent->dino, &copy = bent->copy;
  const truth::Deformation& bend = bent->bend;
  const CoarseSource coarse = coarse_source(dino, sphere_map(dino).directions, 1000);
  const int nc = static_cast<int>(coarse.vertices.size());
  EXPECT_NEAR(nc, 1000, 50);
  EXPECT_EQ(static_cast<int>(coarse.triangles.size()), 2 * nc - 4);  // closed, genus 0
  for (const Tri& t : coarse.triangles)
    for (int k : t) ASSERT_TRUE(k >= 0 && k < nc);
  const double full = fit_error(dino, copy, bend, {});
  const double two_level = fit_error(dino, copy, bend, {}, &coarse);
  std::printf("bent dino, fit's error: %.3f %% with the stiff stages on %d vertices, %.3f %% on all %d\n",
              100 * two_level, nc, 100 * full, dino.num_vertices());
  EXPECT_LT(two_level, 1.2 * full);
}

// Pins (landmarks and their matches) carry the fit where closest points do not: the dino fitted
// onto its bent copy with 8 of its vertices pinned to their true places, at full resolution and with
// the stiff stages on a coarse copy (whose vertices need not include the pinned ones). A pin on no
// source vertex is refused.
TEST(SurfaceFit, PinnedVerticesCarryTheFit) {
  const std::optional<BentDino> bent = bent_dino();
  if (!bent) GTEST_SKIP() << "no CGAL data mesh dino.off";
  const TriMesh &dino = bent->dino, &copy = bent->copy;
  const truth::Deformation& bend = bent->bend;
  const ClosestPointQuery on_copy(copy);
  const double diag = bounding_box(dino).diagonal();
  std::vector<FitPin> pins;
  for (int v : truth::farthest_point_samples(dino, 8)) pins.push_back({v, bend.forward(dino.positions[v])});
  const CoarseSource coarse = coarse_source(dino, sphere_map(dino).directions, 1000);
  const auto error = [&](const std::vector<FitPin>& p, const CoarseSource* c) {
    const std::vector<Vec3> y = fit_surface(dino, dino.positions, copy, on_copy, nullptr, {}, c, p);
    double sum = 0, pinned = 0;
    for (size_t v = 0; v < y.size(); ++v) sum += (y[v] - bend.forward(dino.positions[v])).norm();
    for (const FitPin& pin : p) pinned = std::max(pinned, (y[pin.vertex] - pin.point).norm());
    return std::pair{sum / static_cast<double>(y.size()) / diag, pinned / diag};
  };
  for (const CoarseSource* c : {static_cast<const CoarseSource*>(nullptr), &coarse}) {
    const auto [free, unused] = error({}, c);
    const auto [pinned, miss] = error(pins, c);
    std::printf("bent dino%s, fit's error: %.3f %% with 8 pins (largest miss %.3f %%), %.3f %% without\n",
                c ? " (coarse stages)" : "", 100 * pinned, 100 * miss, 100 * free);
    EXPECT_LT(pinned, 0.8 * free);
    EXPECT_LT(miss, 0.002);
  }
  EXPECT_THROW((void)fit_surface(dino, dino.positions, copy, on_copy, nullptr, {}, nullptr,
                                 {{dino.num_vertices(), Vec3::Zero()}}),
               InvalidInput);
}

// A coarse source that names a vertex the source lacks, or a triangle over a vertex it lacks, is
// refused before anything is fitted.
TEST(SurfaceFit, ACoarseSourceNotOverTheSourcesVerticesIsRefused) {
  const TriMesh g = make_shape("letter_g", {.resolution = 8});
  const ClosestPointQuery on_g(g);
  const CoarseSource wrong_vertex{{{0, 1, 2}, {0, 2, 1}}, {0, 1, g.num_vertices()}};
  const CoarseSource wrong_triangle{{{0, 1, 3}, {0, 3, 1}}, {0, 1, 2}};
  EXPECT_THROW((void)fit_surface(g, g.positions, g, on_g, nullptr, {}, &wrong_vertex), InvalidInput);
  EXPECT_THROW((void)fit_surface(g, g.positions, g, on_g, nullptr, {}, &wrong_triangle), InvalidInput);
}

// A negative count of fine stages counts as none: every stage on the coarse source, the result
// carried to the source's vertices (no stage past the last is run).
TEST(SurfaceFit, NegativeFineStagesRunEveryStageOnTheCoarseSource) {
  const TriMesh g = make_shape("letter_g", {.resolution = 8});
  const ClosestPointQuery on_g(g);
  const CoarseSource coarse = coarse_source(g, sphere_map(g).directions, g.num_vertices() / 2);
  const auto none = fit_surface(g, g.positions, g, on_g, nullptr, {.fine_stages = 0}, &coarse);
  const auto negative = fit_surface(g, g.positions, g, on_g, nullptr, {.fine_stages = -2}, &coarse);
  ASSERT_EQ(none.size(), negative.size());
  for (size_t v = 0; v < none.size(); ++v) EXPECT_EQ(none[v], negative[v]);
}

}  // namespace
}  // namespace mm
