// Weight interpretation (blend/blend.h): the relative form, the average and the mean, masks.
#include <gtest/gtest.h>

#include "blend_sets.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/blender.h"
#include "multimorph/blend/masks.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

using namespace mm::test;

TEST(Blend, WeightOneOnATargetReproducesItExactly) {
  const CompatibleSet set = make_set(4);
  for (int t = 0; t < 4; ++t) {
    std::vector<double> w(4, 0.0);
    w[t] = 1.0;
    for (BlendOptions o : {BlendOptions{}, BlendOptions{.mode = BlendMode::average},
                           BlendOptions{.base_weight_counts = true}, BlendOptions{.base = 2}}) {
      EXPECT_EQ(blend_positions(set, w, o), set.shapes[t]) << "object " << t << " mode " << to_string(o.mode);
    }
  }
}

TEST(Blend, AllWeightsZeroInRelativeModeGiveTheBase) {
  const CompatibleSet set = make_set(3);
  const std::vector<double> zero(3, 0.0);
  EXPECT_EQ(blend_positions(set, zero), set.shapes[0]);
  EXPECT_EQ(blend_positions(set, zero, {.base = 1}), set.shapes[1]);
  // The base's own weight is ignored in relative mode (eq. 5.2.1).
  EXPECT_EQ(blend_positions(set, std::vector<double>{0.7, 0, 0}), set.shapes[0]);
}

TEST(Blend, RelativeModeIsEquation521) {
  const CompatibleSet set = make_set(4);
  const std::vector<double> w = {0.3, 0.25, -0.5, 1.5};  // extrapolation allowed
  const auto m = blend_positions(set, w, {.base = 1});
  for (int v = 0; v < set.num_vertices(); ++v) {
    Vec3 expected = set.shapes[1][v];
    for (int i : {0, 2, 3}) expected += w[i] * (set.shapes[i][v] - set.shapes[1][v]);
    EXPECT_LE((m[v] - expected).norm(), 1e-12 * diag(set));
  }
}

TEST(Blend, AverageWithEqualWeightsEqualsMean) {
  const CompatibleSet set = make_set(5);
  const auto mean = blend_positions(set, std::vector<double>(5, 0.0), {.mode = BlendMode::mean});
  for (double w : {0.2, 1.0, 3.7}) {
    const auto avg = blend_positions(set, std::vector<double>(5, w), {.mode = BlendMode::average});
    for (int v = 0; v < set.num_vertices(); ++v) EXPECT_LE((avg[v] - mean[v]).norm(), 1e-12 * diag(set));
  }
  // and the mean really is (1/n) Σ T_i
  for (int v = 0; v < set.num_vertices(); ++v) {
    Vec3 s = Vec3::Zero();
    for (const auto& shape : set.shapes) s += shape[v];
    EXPECT_LE((mean[v] - s / 5.0).norm(), 1e-12 * diag(set));
  }
}

TEST(Blend, AverageIsEquation821AndDividesByTheSum) {
  const CompatibleSet set = make_set(3);
  const std::vector<double> w = {1.0, 1.0, 2.0};
  const auto m = blend_positions(set, w, {.mode = BlendMode::average});
  for (int v = 0; v < set.num_vertices(); ++v) {
    const Vec3 expected = (set.shapes[0][v] + set.shapes[1][v] + 2.0 * set.shapes[2][v]) / 4.0;
    EXPECT_LE((m[v] - expected).norm(), 1e-12 * diag(set));
  }
  // (100 %, 100 %) looks like (50 %, 50 %) — the side effect the thesis notes
  const auto a = blend_positions(set, std::vector<double>{0, 1, 1}, {.mode = BlendMode::average});
  const auto b = blend_positions(set, std::vector<double>{0, 0.5, 0.5}, {.mode = BlendMode::average});
  for (int v = 0; v < set.num_vertices(); ++v) EXPECT_LE((a[v] - b[v]).norm(), 1e-12 * diag(set));
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, -1, 0}, {.mode = BlendMode::average}), InvalidInput);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 0, 0}, {.base_weight_counts = true}), InvalidInput);
}

TEST(Blend, BaseWeightCountingNormalizesOverAllObjects) {
  const CompatibleSet set = make_set(2);
  // base 1, target 1: half way; with weights summing to 1 it is plain relative mode.
  const auto half = blend_positions(set, std::vector<double>{1, 1}, {.base_weight_counts = true});
  const auto relative_half = blend_positions(set, std::vector<double>{0, 0.5});
  const auto plain = blend_positions(set, std::vector<double>{0.3, 0.7});
  const auto counted = blend_positions(set, std::vector<double>{0.3, 0.7}, {.base_weight_counts = true});
  for (int v = 0; v < set.num_vertices(); ++v) {
    EXPECT_LE((half[v] - relative_half[v]).norm(), 1e-12 * diag(set));
    EXPECT_LE((plain[v] - counted[v]).norm(), 1e-12 * diag(set));
  }
}

TEST(Blend, RejectsBadArguments) {
  const CompatibleSet set = make_set(3);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, 0}), InvalidInput);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, NAN, 0}), InvalidInput);
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{1, 0, 0}, {.base = 3}), InvalidInput);
  BlendOptions masked;
  masked.masks = {{}, std::vector<double>(5, 1.0), {}};  // wrong size
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 1, 0}, masked), InvalidInput);
  masked.masks = {std::vector<double>(set.num_vertices(), 1.0), {}, {}};  // on the base
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 1, 0}, masked), InvalidInput);
  EXPECT_EQ(parse_blend_mode("average"), BlendMode::average);
  EXPECT_THROW((void)parse_blend_mode("sum"), InvalidInput);
}

TEST(Blend, MaskLimitsATargetToItsVertices) {
  const CompatibleSet set = make_set(3);
  const int nv = set.num_vertices();
  std::vector<double> mask(nv, 0.0);
  for (int v = 0; v < nv / 3; ++v) mask[v] = 1.0;
  mask[nv / 3] = 0.5;
  BlendOptions o;
  o.masks = {{}, mask, {}};
  const std::vector<double> w = {0, 0.8, 0.4};
  const auto masked = blend_positions(set, w, o);
  const auto full = blend_positions(set, w);
  const auto only2 = blend_positions(set, std::vector<double>{0, 0, 0.4});
  for (int v = 0; v < nv; ++v) {
    if (mask[v] == 1.0) EXPECT_LE((masked[v] - full[v]).norm(), 1e-12 * diag(set));
    if (mask[v] == 0.0) EXPECT_LE((masked[v] - only2[v]).norm(), 1e-12 * diag(set));
  }
  const Vec3 expected = only2[nv / 3] + 0.5 * 0.8 * (set.shapes[1][nv / 3] - set.shapes[0][nv / 3]);
  EXPECT_LE((masked[nv / 3] - expected).norm(), 1e-12 * diag(set));
}
}  // namespace
}  // namespace mm

namespace mm {
namespace {

using namespace mm::test;

// In-betweens (3ds Max's progressive morph): the target's delta follows the piecewise-linear path
// base -> in-between(s) -> target, each reached exactly at its weight, the end segments extended.
TEST(Inbetweens, TheTargetsDeltaFollowsThePathThroughThem) {
  const CompatibleSet set = make_set(4);
  const auto& B = set.shapes[0];
  const auto& T = set.shapes[1];
  const auto& I = set.shapes[2];  // T's shape at 0.4
  const auto& J = set.shapes[3];  // T's shape at 0.8
  const BlendOptions one{.inbetweens = {{.target = 1, .object = 2, .weight = 0.4}}};
  const auto at = [&](double x, const BlendOptions& o) {
    return blend_positions(set, std::vector<double>{0, x, 0, 0}, o);
  };
  EXPECT_EQ(at(0.4, one), I);  // exactly the in-between at its weight
  EXPECT_EQ(at(1.0, one), T);
  EXPECT_EQ(at(0.0, one), B);
  const auto expect_near = [&](const std::vector<Vec3>& got, auto&& expected, const char* what, double within = 1e-12) {
    double worst = 0;
    for (int v = 0; v < set.num_vertices(); ++v) worst = std::max(worst, (got[v] - expected(v)).norm());
    EXPECT_LT(worst, within) << what;
  };
  expect_near(
      at(0.2, one), [&](int v) { return Vec3(0.5 * B[v] + 0.5 * I[v]); }, "half way to the in-between");
  expect_near(
      at(0.7, one), [&](int v) { return Vec3(I[v] + 0.5 * (T[v] - I[v])); }, "half way on to the target");
  expect_near(
      at(1.3, one), [&](int v) { return Vec3(I[v] + 1.5 * (T[v] - I[v])); }, "beyond 1: the last segment");
  expect_near(
      at(-0.2, one), [&](int v) { return Vec3(B[v] - 0.5 * (I[v] - B[v])); }, "below 0: the first segment");
  // Two in-betweens, given in any order.
  const BlendOptions two{
      .inbetweens = {{.target = 1, .object = 3, .weight = 0.8}, {.target = 1, .object = 2, .weight = 0.4}}};
  EXPECT_EQ(at(0.8, two), J);
  expect_near(
      at(0.6, two), [&](int v) { return Vec3(0.5 * I[v] + 0.5 * J[v]); }, "between the in-betweens");
  expect_near(
      at(0.9, two), [&](int v) { return Vec3(0.5 * J[v] + 0.5 * T[v]); }, "between the last and the target");
  // The coefficients are what every blend uses: the float Blender agrees.
  Blender blender(set, {.blend = two});
  blender.set_weights(std::vector<double>{0, 0.6, 0, 0});
  const TriMesh mesh = blender.mesh();
  expect_near(
      mesh.positions, [&](int v) { return Vec3(0.5 * I[v] + 0.5 * J[v]); }, "the Blender (float)", 1e-6 * diag(set));
}

TEST(Inbetweens, MeanModeCountsOnlyTheObjectsThatAreNotInBetweens) {
  const CompatibleSet set = make_set(3);
  const std::vector<double> c =
      relative_coefficients(std::vector<double>{0, 0, 0},
                            {.mode = BlendMode::mean, .inbetweens = {{.target = 1, .object = 2, .weight = 0.5}}});
  // Two objects count: the target's 1/2 is exactly the in-between's weight, so the in-between alone.
  EXPECT_EQ(c, (std::vector<double>{0, 0, 1}));
}

TEST(Inbetweens, BadInBetweensAreRefused) {
  const CompatibleSet set = make_set(4);
  const std::vector<double> w = {0, 0.5, 0, 0};
  for (const std::vector<Inbetween>& bad : std::vector<std::vector<Inbetween>>{
           {{.target = 1, .object = 2, .weight = 0}},    // at 0
           {{.target = 1, .object = 2, .weight = 1}},    // at 1
           {{.target = 1, .object = 2, .weight = 1.5}},  // outside
           {{.target = 1, .object = 2, .weight = 0.5},
            {.target = 1, .object = 3, .weight = 0.5}},  // twice at one weight
           {{.target = 1, .object = 0, .weight = 0.5}},  // the base
           {{.target = 0, .object = 2, .weight = 0.5}},  // the base as target
           {{.target = 1, .object = 1, .weight = 0.5}},  // its own target
           {{.target = 1, .object = 7, .weight = 0.5}},  // unknown
           {{.target = 1, .object = 2, .weight = 0.3}, {.target = 3, .object = 2, .weight = 0.6}},  // used twice
           {{.target = 1, .object = 2, .weight = 0.3}, {.target = 2, .object = 3, .weight = 0.6}},  // chained
       })
    EXPECT_THROW((void)blend_positions(set, w, {.inbetweens = bad}), InvalidInput) << bad.size();
  // An in-between object with a weight of its own.
  EXPECT_THROW((void)blend_positions(set, std::vector<double>{0, 0.5, 0.2, 0},
                                     {.inbetweens = {{.target = 1, .object = 2, .weight = 0.5}}}),
               InvalidInput);
}

}  // namespace
}  // namespace mm
