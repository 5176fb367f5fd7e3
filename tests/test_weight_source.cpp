// The ways of giving weights (blend/weight_source.h), each resolved against a set and its mode.
#include <gtest/gtest.h>

#include "blend_sets.h"
#include "multimorph/blend/weight_source.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

TEST(WeightSource, NoneIsTheBaseAloneExceptInMeanMode) {
  const CompatibleSet set = test::make_set(3, 8, 6);
  EXPECT_EQ(resolve_weights(std::monostate{}, set, {.base = 2}).weights, (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(resolve_weights(std::monostate{}, set, {.mode = BlendMode::mean}).weights, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(describe_weights(set, {.mode = BlendMode::mean}, {0, 0, 0}, false), "weights (mean): every object 1/3");
}

TEST(WeightSource, ShortListSkipsTheBaseInRelativeModeOnly) {
  const CompatibleSet set = test::make_set(3, 8, 6);
  const ResolvedWeights r = resolve_weights(WeightList{"0.25,0.75"}, set, {.base = 1});
  EXPECT_EQ(r.weights, (std::vector<double>{0.25, 0, 0.75}));
  EXPECT_TRUE(r.origin.empty());
  EXPECT_EQ(describe_weights(set, {.base = 1}, r.weights, true),
            "weights (relative, base obj1): obj0=0.25 obj1=0 (base, ignored) obj2=0.75");
  EXPECT_THROW((void)resolve_weights(WeightList{"0.25,0.75"}, set, {.mode = BlendMode::average}), InvalidInput);
  EXPECT_EQ(resolve_weights(WeightList{"obj2=0.5"}, set, {}).weights, (std::vector<double>{0, 0, 0.5}));
}

TEST(WeightSource, PointsOfTheMorphingSpaces) {
  const CompatibleSet three = test::make_set(3, 8, 6);
  // The triangle's first corner is at 90 degrees: object 0 alone.
  const ResolvedWeights top = resolve_weights(PolygonPoint{.point = {0, 1}}, three, {});
  EXPECT_NEAR(top.weights[0], 1, 1e-12);
  EXPECT_EQ(top.origin, "point (0, 1) in the 3-gon, wachspress coordinates");
  const ResolvedWeights out = resolve_weights(PolygonPoint{.point = {0, 2}, .options = {.clamp = true}}, three, {});
  EXPECT_EQ(out.origin, "point (0, 2) in the 3-gon, wachspress coordinates: outside, clamped to (0, 1)");
  EXPECT_THROW((void)resolve_weights(PolygonPoint{.point = {0, 2}}, three, {}), InvalidInput);

  const CompatibleSet four = test::make_set(4, 8, 6);
  const ResolvedWeights corner = resolve_weights(PolyhedronPoint{.point = {0, 0, 1}}, four, {});
  EXPECT_NEAR(corner.weights[0], 1, 1e-12);
  EXPECT_EQ(corner.origin, "point (0, 0, 1) in the tetrahedron");
}

TEST(WeightSource, TableRecordOnePerObjectOrPerTarget) {
  const CompatibleSet set = test::make_set(3, 8, 6);
  const DataTable table{.source = "t.csv", .columns = {"a", "b"}, .records = {{"0", "10"}, {"2", "30"}}};
  const ResolvedWeights r = resolve_weights(TableRecord{.table = table, .record = 1, .columns = {"a", "b"}}, set, {});
  EXPECT_EQ(r.weights, (std::vector<double>{0, 1, 1}));  // min/max normalized, the base left out
  EXPECT_EQ(r.origin, "record 1 of t.csv, min/max normalized");
  const ResolvedWeights raw = resolve_weights(
      TableRecord{
          .table = table, .record = 0, .columns = {"-", "a", "b"}, .options = {.normalization = Normalization::none}},
      set, {});
  EXPECT_EQ(raw.weights, (std::vector<double>{0, 0, 10}));
  EXPECT_THROW((void)resolve_weights(TableRecord{.table = table, .record = 0, .columns = {"a"}}, set, {}),
               InvalidInput);
}

TEST(WeightSource, BaseOutOfRangeIsRefused) {
  const CompatibleSet set = test::make_set(2, 8, 6);
  EXPECT_THROW((void)resolve_weights(std::monostate{}, set, {.base = 2}), InvalidInput);
}

}  // namespace
}  // namespace mm
