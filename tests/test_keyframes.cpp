// Keyframes: interpolation at and between keys, clamping, refused keys, point keys.
#include <gtest/gtest.h>

#include "multimorph/anim/keyframes.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

Animation three_keys(Interpolation kind) {
  Animation a(3, {.interpolation = kind});
  a.add_key(2.0, std::vector<double>{0, 0, 1});  // out of order on purpose: keys are sorted
  a.add_key(0.0, std::vector<double>{1, 0, 0});
  a.add_key(1.0, std::vector<double>{0, 1, 0});
  return a;
}

void expect_weights(const std::vector<double>& got, const std::vector<double>& want, double tol = 1e-14) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "weight " << i;
}

TEST(Keyframes, EveryInterpolationPassesThroughTheKeys) {
  for (Interpolation kind : {Interpolation::linear, Interpolation::step, Interpolation::cubic}) {
    const Animation a = three_keys(kind);
    ASSERT_EQ(a.keys().size(), 3u);
    EXPECT_EQ(a.keys()[0].time, 0.0);
    for (const Keyframe& k : a.keys()) expect_weights(a.evaluate(k.time), k.weights);
  }
}

TEST(Keyframes, LinearBetweenKeys) {
  const Animation a = three_keys(Interpolation::linear);
  expect_weights(a.evaluate(0.25), {0.75, 0.25, 0});
  expect_weights(a.evaluate(1.5), {0, 0.5, 0.5});
}

TEST(Keyframes, StepHoldsUntilTheNextKey) {
  const Animation a = three_keys(Interpolation::step);
  expect_weights(a.evaluate(0.999), {1, 0, 0});
  expect_weights(a.evaluate(1.0), {0, 1, 0});
  expect_weights(a.evaluate(1.7), {0, 1, 0});
}

TEST(Keyframes, CubicIsCatmullRomAndC1) {
  const Animation a = three_keys(Interpolation::cubic);
  // Tangents: first/last one-sided, inner central: m_1 = (w_2 - w_0) / 2.
  const auto m = a.cubic_tangents();
  expect_weights(m[0], {-1, 1, 0});
  expect_weights(m[1], {-0.5, 0, 0.5});
  expect_weights(m[2], {0, -1, 1});
  // Hermite at s = 1/2 on [0, 1]: (w0 + w1)/2 + (m0 - m1)/8.
  expect_weights(a.evaluate(0.5), {0.5 + (-1 + 0.5) / 8.0, 0.5 + (1.0 - 0.0) / 8.0, (0 - 0.5) / 8.0});
  // C1: one-sided difference quotients agree at the inner key.
  const double h = 1e-6;
  const auto l = a.evaluate(1.0 - h), c = a.evaluate(1.0), r = a.evaluate(1.0 + h);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((c[i] - l[i]) / h, (r[i] - c[i]) / h, 1e-4);
}

TEST(Keyframes, CubicWithTwoKeysIsLinear) {
  Animation a(2, {.interpolation = Interpolation::cubic});
  a.add_key(0.0, std::vector<double>{0, 0});
  a.add_key(4.0, std::vector<double>{0, 1});
  expect_weights(a.evaluate(1.0), {0, 0.25}, 1e-15);
}

TEST(Keyframes, CubicOvershootsAsDocumented) {
  Animation a(2, {.interpolation = Interpolation::cubic});
  for (double t : {0.0, 1.0, 2.0, 3.0}) a.add_key(t, std::vector<double>{0, t < 1.5 ? 0.0 : 1.0});
  EXPECT_GT(a.evaluate(2.5)[1], 1.0);  // keys 0, 0, 1, 1 rise above 1 before the last key
  EXPECT_LT(a.evaluate(0.5)[1], 0.0);
}

TEST(Keyframes, ClampedOutsideTheKeyRange) {
  Animation a(2);
  a.add_key(1.0, std::vector<double>{0, 0.2});
  a.add_key(3.0, std::vector<double>{0, 0.8});
  expect_weights(a.evaluate(0.0), {0, 0.2});
  expect_weights(a.evaluate(100.0), {0, 0.8});
  EXPECT_EQ(a.start_time(), 1.0);
  EXPECT_EQ(a.end_time(), 3.0);
}

TEST(Keyframes, DuplicateTimeIsRefused) {
  Animation a(2);
  a.add_key(1.0, std::vector<double>{0, 1});
  try {
    a.add_key(1.0, std::vector<double>{0, 0.5});
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("exists already"), std::string::npos) << e.what();
  }
  EXPECT_EQ(a.keys().size(), 1u);
  EXPECT_EQ(a.keys()[0].weights[1], 1.0);  // the first key is kept
}

TEST(Keyframes, BadKeysAreRefused) {
  Animation a(3);
  EXPECT_THROW(a.add_key(0.0, std::vector<double>{1, 0}), InvalidInput);
  EXPECT_THROW(a.add_key(-1.0, std::vector<double>{1, 0, 0}), InvalidInput);
  EXPECT_THROW(a.add_key(std::nan(""), std::vector<double>{1, 0, 0}), InvalidInput);
  EXPECT_THROW(a.add_key(0.0, std::vector<double>{1, std::numeric_limits<double>::infinity(), 0}), InvalidInput);
  EXPECT_THROW(a.add_point_key(0.0, {5.0, 5.0}), InvalidInput);  // outside the triangle
  EXPECT_THROW(Animation(3, {.base = 3}), InvalidInput);
  EXPECT_THROW(Animation(3, {.names = {"a", "b"}}), InvalidInput);
}

TEST(Keyframes, PlayingNeedsTwoKeys) {
  Animation a(2);
  EXPECT_THROW((void)a.evaluate(0.0), InvalidInput);
  a.add_key(0.0, std::vector<double>{1, 0});
  EXPECT_THROW((void)a.evaluate(0.0), InvalidInput);
  a.add_key(1.0, std::vector<double>{0, 1});
  EXPECT_NO_THROW((void)a.evaluate(0.5));
}

TEST(Keyframes, PointKeysUseTheChosenCoordinates) {
  for (PolygonCoordinates kind : {PolygonCoordinates::wachspress, PolygonCoordinates::mean_value}) {
    Animation a(4, {.coordinates = kind});
    const Vec2 p(0.2, -0.1);
    a.add_point_key(0.0, p);
    ASSERT_TRUE(a.keys()[0].point.has_value());
    expect_weights(a.keys()[0].weights, polygon_weights(4, p, {.coordinates = kind}).weights);
  }
  // Object 0 is the top vertex of the polygon.
  Animation a(3);
  a.add_point_key(0.0, {0.0, 1.0});
  expect_weights(a.keys()[0].weights, {1, 0, 0});
}

TEST(Keyframes, CoefficientsFollowTheMode) {
  Animation a(2, {.mode = BlendMode::average});
  a.add_key(0.0, std::vector<double>{1, 1});
  a.add_key(1.0, std::vector<double>{1, 3});
  expect_weights(a.coefficients(1.0), {0, 0.75});
  a.set_mode(BlendMode::mean);
  expect_weights(a.coefficients(0.3), {0, 0.5});
}

TEST(Keyframes, InterpolationNames) {
  for (Interpolation kind : {Interpolation::linear, Interpolation::step, Interpolation::cubic})
    EXPECT_EQ(parse_interpolation(to_string(kind)), kind);
  EXPECT_THROW((void)parse_interpolation("bezier"), InvalidInput);
}

}  // namespace
}  // namespace mm
