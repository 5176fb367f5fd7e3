// Weight interpretation (blend/blend.h): the relative form, the average and the mean, masks.
#include <gtest/gtest.h>

#include <cstdio>

#include "blend_sets.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/blender.h"
#include "multimorph/blend/masks.h"
#include "multimorph/core/errors.h"
#include "rigid_shapes.h"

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

// The smooth path (InbetweenPath::smooth): through every in-between at its weight, bent between
// them, the straight line without in-betweens, C1, straight beyond 0 and 1.
TEST(Inbetweens, TheSmoothPathPassesThroughEveryInbetweenAndBendsBetweenThem) {
  const CompatibleSet set = make_set(5);
  const auto& B = set.shapes[0];
  const auto& T = set.shapes[1];
  const auto& I = set.shapes[2];  // T's shape at 0.3
  const auto& J = set.shapes[3];  // T's shape at 0.8
  const std::vector<Inbetween> two = {{.target = 1, .object = 3, .weight = 0.8},
                                      {.target = 1, .object = 2, .weight = 0.3}};
  const BlendOptions smooth{.inbetweens = two, .inbetween_path = InbetweenPath::smooth};
  const BlendOptions linear{.inbetweens = two};
  const auto at = [&](double x, const BlendOptions& o) {
    return blend_positions(set, std::vector<double>{0, x, 0, 0, 0.25}, o);
  };
  const auto distance = [&](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double worst = 0;
    for (int v = 0; v < set.num_vertices(); ++v) worst = std::max(worst, (a[v] - b[v]).norm());
    return worst / diag(set);
  };
  // Exact at 0, at every in-between and at 1 (object 4 has no in-betweens and moves the same in both).
  const auto with4 = [&](const std::vector<Vec3>& shape) {
    std::vector<Vec3> out = shape;
    for (int v = 0; v < set.num_vertices(); ++v) out[v] += 0.25 * (set.shapes[4][v] - B[v]);
    return out;
  };
  EXPECT_LT(distance(at(0.0, smooth), with4(B)), 1e-12);
  EXPECT_LT(distance(at(0.3, smooth), with4(I)), 1e-12);
  EXPECT_LT(distance(at(0.8, smooth), with4(J)), 1e-12);
  EXPECT_LT(distance(at(1.0, smooth), with4(T)), 1e-12);
  // Between them it bends away from the straight segments (these deltas are 0.2 of the diagonal or so).
  for (double x : {0.15, 0.55, 0.9}) EXPECT_GT(distance(at(x, smooth), at(x, linear)), 1e-3) << x;
  // C1 at the in-betweens and at the ends; straight beyond them, along the end tangents.
  const double h = 1e-4;
  for (double x : {0.3, 0.8, 0.0, 1.0}) {
    const auto before = at(x - h, smooth), here = at(x, smooth), after = at(x + h, smooth);
    double kink = 0;
    for (int v = 0; v < set.num_vertices(); ++v) kink = std::max(kink, (after[v] - 2 * here[v] + before[v]).norm());
    EXPECT_LT(kink / diag(set), 1e-6) << x;  // O(h²) where C1, O(h) at a corner
  }
  for (double x : {-0.5, 1.5}) {
    const auto a = at(x, smooth), b = at(x + 0.1, smooth), c = at(x + 0.2, smooth);
    double bend = 0;
    for (int v = 0; v < set.num_vertices(); ++v) bend = std::max(bend, (a[v] - 2 * b[v] + c[v]).norm());
    EXPECT_LT(bend / diag(set), 1e-12) << x;
  }
  // One in-between: the parabola through the base, it and the target (Lagrange at 0, w, 1).
  const double w = 0.3;
  const BlendOptions one{.inbetweens = {{.target = 1, .object = 2, .weight = w}},
                         .inbetween_path = InbetweenPath::smooth};
  for (double x : {0.1, 0.6, 0.95}) {
    const auto got = blend_positions(set, std::vector<double>{0, x, 0, 0, 0}, one);
    std::vector<Vec3> want(set.num_vertices());
    for (int v = 0; v < set.num_vertices(); ++v)
      want[v] = B[v] + x * (x - 1) / (w * (w - 1)) * (I[v] - B[v]) + x * (x - w) / (1 - w) * (T[v] - B[v]);
    EXPECT_LT(distance(got, want), 1e-12) << x;
  }
  // No in-betweens: the straight line, bit for bit.
  for (double x : {-0.3, 0.4, 1.7})
    EXPECT_EQ(blend_positions(set, std::vector<double>{0, x, 0, 0, 0.5}, {.inbetween_path = InbetweenPath::smooth}),
              blend_positions(set, std::vector<double>{0, x, 0, 0, 0.5}));
  // The slope is the path's derivative: central differences between nodes; at a node (C1, not C2)
  // the same on both sides, and the one-sided differences approach it.
  const auto coefficients = [&](double x) {
    return apply_inbetweens({0, x, 0, 0, 0.25}, 0, two, InbetweenPath::smooth);
  };
  const std::vector<double> dc = {0, 1, 0, 0, 0};
  for (double x : {-0.2, 0.2, 0.5, 0.9, 1.2}) {
    const std::vector<double> slope =
        apply_inbetweens_slope(std::vector<double>{0, x, 0, 0, 0.25}, dc, 0, two, +1, InbetweenPath::smooth);
    const std::vector<double> up = coefficients(x + h), down = coefficients(x - h);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(slope[i], (up[i] - down[i]) / (2 * h), 1e-6) << x << " " << i;
  }
  for (double x : {0.0, 0.3, 0.8, 1.0}) {
    const std::vector<double> after =
        apply_inbetweens_slope(std::vector<double>{0, x, 0, 0, 0.25}, dc, 0, two, +1, InbetweenPath::smooth);
    const std::vector<double> before =
        apply_inbetweens_slope(std::vector<double>{0, x, 0, 0, 0.25}, dc, 0, two, -1, InbetweenPath::smooth);
    const std::vector<double> up = coefficients(x + h), here = coefficients(x), down = coefficients(x - h);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(before[i], after[i], 1e-12) << x << " " << i;
      EXPECT_NEAR(after[i], (up[i] - here[i]) / h, 1e-2) << x << " " << i;
      EXPECT_NEAR(before[i], (here[i] - down[i]) / h, 1e-2) << x << " " << i;
    }
  }
  EXPECT_THROW((void)parse_inbetween_path("curvy"), InvalidInput);
  EXPECT_EQ(parse_inbetween_path(to_string(InbetweenPath::smooth)), InbetweenPath::smooth);
}

// On a turning shape the smooth path through two in-betweens stays nearer the turn than the
// straight segments: the knight's head turned 30° and 60° as in-betweens of the 90° knight.
TEST(Inbetweens, TheSmoothPathFollowsTheKnightsTurnCloserThanStraightSegments) {
  const TriMesh t = tube();
  const CompatibleSet set = set_of({t, knight(t, 90), knight(t, 30), knight(t, 60)});
  const std::vector<Inbetween> ib = {{.target = 1, .object = 2, .weight = 1.0 / 3},
                                     {.target = 1, .object = 3, .weight = 2.0 / 3}};
  double worst_linear = 0, worst_smooth = 0;
  for (double x : {1.0 / 6, 0.5, 5.0 / 6}) {
    const TriMesh want = knight(t, 90 * x);
    const auto error = [&](InbetweenPath path) {
      const auto got =
          blend_positions(set, std::vector<double>{0, x, 0, 0}, {.inbetweens = ib, .inbetween_path = path});
      double worst = 0;
      for (int v = 0; v < set.num_vertices(); ++v) worst = std::max(worst, (got[v] - want.positions[v]).norm());
      return worst / kLength;
    };
    worst_linear = std::max(worst_linear, error(InbetweenPath::linear));
    worst_smooth = std::max(worst_smooth, error(InbetweenPath::smooth));
  }
  std::printf(
      "knight 0-90 deg via 30 and 60: worst vertex off the turn, linear %.3f %%, smooth %.3f %% of its length\n",
      100 * worst_linear, 100 * worst_smooth);
  EXPECT_LT(worst_smooth, 0.4 * worst_linear);  // 0.31 % against 1.19 %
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
