// The weight track: exact where the weights are affine in time, resampled in average mode where
// normalization makes them rational, within kResampleTolerance, with work bounded by the curve
// rather than by the frames a long interval holds.
#include <gtest/gtest.h>

#include <algorithm>

#include "multimorph/anim/weight_track.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

// The track's value of target j at t, by linear interpolation between its samples.
double linear_at(const WeightTrack& track, double t, std::size_t j) {
  const std::size_t m = static_cast<std::size_t>(track.objects - 1);
  const auto it = std::upper_bound(track.times.begin(), track.times.end(), t);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - track.times.begin()), 1, track.times.size() - 1);
  const double t0 = track.times[k - 1], t1 = track.times[k], s = (t - t0) / (t1 - t0);
  return (1 - s) * track.values[(k - 1) * m + j] + s * track.values[k * m + j];
}

// The track's weights at t as a glTF client plays them (LINEAR or CUBICSPLINE with each key's own
// in- and out-tangents).
std::vector<double> play(const WeightTrack& track, double t) {
  const std::size_t m = static_cast<std::size_t>(track.objects - 1);
  if (track.interpolation != Interpolation::cubic) {
    std::vector<double> g(m);
    for (std::size_t j = 0; j < m; ++j) g[j] = linear_at(track, t, j);
    return g;
  }
  const auto it = std::upper_bound(track.times.begin(), track.times.end(), t);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - track.times.begin()), 1, track.times.size() - 1);
  const double t0 = track.times[k - 1], h = track.times[k] - t0, s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
  const auto v = [&](std::size_t key, std::size_t part, std::size_t j) {
    return track.values[(3 * key + part) * m + j];
  };
  std::vector<double> g(m);
  for (std::size_t j = 0; j < m; ++j)
    g[j] = (2 * s3 - 3 * s2 + 1) * v(k - 1, 1, j) + (s3 - 2 * s2 + s) * h * v(k - 1, 2, j) +
           (-2 * s3 + 3 * s2) * v(k, 1, j) + (s3 - s2) * h * v(k, 0, j);
  return g;
}

// Base 0 and target 3 with in-betweens 1 at 0.3 and 2 at 0.7; target 3's weight goes 0 → 1 →
// −0.2 → 1.5 (crossing each in-between between keys, and past both ends of its path); every key
// sums to 1, so average mode is affine too.
Animation with_inbetweens(Interpolation kind, BlendMode mode = BlendMode::relative) {
  Animation a(4, {.interpolation = kind, .mode = mode, .inbetweens = {{3, 1, 0.3}, {3, 2, 0.7}}});
  a.add_key(0.0, std::vector<double>{1.0, 0.0, 0.0, 0.0});
  a.add_key(1.0, std::vector<double>{0.0, 0.0, 0.0, 1.0});
  a.add_key(2.5, std::vector<double>{1.2, 0.0, 0.0, -0.2});
  a.add_key(3.0, std::vector<double>{-0.5, 0.0, 0.0, 1.5});
  return a;
}

// Keys of different sums in average mode, `length` seconds apart.
Animation average_over(double length, Interpolation kind = Interpolation::linear) {
  Animation a(3, {.interpolation = kind, .mode = BlendMode::average});
  a.add_key(0.0, std::vector<double>{1.0, 0.0, 0.0});
  a.add_key(length, std::vector<double>{0.0, 3.0, 1.0});
  a.add_key(2 * length, std::vector<double>{0.5, 0.5, 4.0});
  return a;
}

TEST(WeightTrack, TargetWeightsAroundAnotherBase) {
  // Base 2, c = (0.1, 0.2, 0, 0.3): M = T2 + Σ c_i (T_i − T2) = T0 + 0.2 (T1−T0) + 0.4 (T2−T0) + 0.3 (T3−T0).
  const auto g = target_weights(std::vector<double>{0.1, 0.2, 0.0, 0.3}, 2);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g[0], 0.2);
  EXPECT_DOUBLE_EQ(g[1], 0.4);
  EXPECT_DOUBLE_EQ(g[2], 0.3);
  EXPECT_THROW((void)target_weights(std::vector<double>{0.1, 0.2}, 2), InvalidInput);
}

TEST(WeightTrack, ShortIntervalsAreSampledAtEveryFrame) {
  const WeightTrack track = weight_track(average_over(1.0), 30.0);
  EXPECT_TRUE(track.resampled);
  EXPECT_EQ(track.times.size(), 61u);  // 2 s at 30 fps: every frame is a sample
  for (std::size_t f = 0; f < track.times.size(); ++f) EXPECT_NEAR(track.times[f], f / 30.0, 1e-12);
  EXPECT_EQ(track.first_weights(), target_weights(average_over(1.0).coefficients(0.0), 0));
}

TEST(WeightTrack, LongIntervalsCostWhatTheirCurveNeeds) {
  // An hour per interval (216,000 frames at 30 fps), and 10⁹ s: the samples the curve needs.
  for (double length : {3600.0, 1e9}) {
    for (Interpolation kind : {Interpolation::linear, Interpolation::cubic}) {
      const Animation a = average_over(length, kind);
      const WeightTrack track = weight_track(a, 30.0);
      EXPECT_TRUE(track.resampled);
      EXPECT_LE(track.times.size(), 2 * kMaxSamplesPerInterval + 1);
      EXPECT_LT(track.times.size(), 2 * 216000u);
      for (std::size_t k = 1; k < track.times.size(); ++k) ASSERT_GT(track.times[k], track.times[k - 1]);
      // Between samples the straight lines stay near the curve (midpoints are checked to the
      // tolerance; anywhere else a few times that).
      for (int i = 1; i < 200; ++i) {
        const double t = 2 * length * i / 200.0 + 0.37;
        const std::vector<double> want = target_weights(a.coefficients(t), 0);
        for (std::size_t j = 0; j < want.size(); ++j)
          EXPECT_NEAR(linear_at(track, t, j), want[j], 10 * kResampleTolerance) << t;
      }
      // At the samples: exact.
      for (std::size_t k = 0; k < track.times.size(); k += 97)
        EXPECT_EQ(track.values[2 * k], target_weights(a.coefficients(track.times[k]), 0)[0]);
    }
  }
}

TEST(WeightTrack, ExactTracksKeepTheKeys) {
  Animation a(3, {.interpolation = Interpolation::linear, .mode = BlendMode::relative});
  a.add_key(0.0, std::vector<double>{0.0, 0.0, 0.0});
  a.add_key(1e9, std::vector<double>{0.0, 1.0, 0.5});
  const WeightTrack track = weight_track(a, 30.0);
  EXPECT_FALSE(track.resampled);
  EXPECT_EQ(track.times, (std::vector<double>{0.0, 1e9}));
  EXPECT_EQ(track.values, (std::vector<double>{0.0, 0.0, 1.0, 0.5}));
}

TEST(WeightTrack, InbetweensGetAKeyAtEveryCornerOfTheirPaths) {
  // Exact in linear and cubic interpolation, relative and average (equal sums) mode: between keys
  // the track plays what the animation's coefficients give, to rounding.
  for (Interpolation kind : {Interpolation::linear, Interpolation::cubic}) {
    for (BlendMode mode : {BlendMode::relative, BlendMode::average}) {
      const Animation a = with_inbetweens(kind, mode);
      const WeightTrack track = weight_track(a, 30.0);
      EXPECT_FALSE(track.resampled);
      EXPECT_GE(track.inbetween_keys, 4u) << to_string(kind);  // 0→1 crosses 0.3 and 0.7, 1→−0.2 both again
      EXPECT_EQ(track.times.size(), 4 + track.inbetween_keys);
      for (int i = 0; i <= 3000; ++i) {
        const double t = i / 1000.0;
        const std::vector<double> want = target_weights(a.coefficients(t), 0), got = play(track, t);
        for (std::size_t j = 0; j < want.size(); ++j)
          ASSERT_NEAR(got[j], want[j], 1e-12) << to_string(kind) << " t " << t;
      }
      // At a corner the in-between is the shape itself: its weight 1, the others 0.
      std::size_t corners = 0;
      for (std::size_t k = 0; k < track.times.size(); ++k) {
        const std::size_t at = (kind == Interpolation::cubic ? 3 * k + 1 : k) * 3;
        const std::vector<double> g(track.values.begin() + at, track.values.begin() + at + 3);
        if (g == std::vector<double>{1, 0, 0} || g == std::vector<double>{0, 1, 0}) ++corners;
      }
      EXPECT_EQ(corners, track.inbetween_keys);
    }
  }
}

TEST(WeightTrack, ResampledTracksFollowTheInbetweensPaths) {
  // Average mode with key sums that differ, an hour long (resampled to the tolerance): the samples
  // plus the corners follow the path everywhere, within the tolerance times the path's steepest
  // slope (1 / 0.3). Without the corners the lines would cut them by far more.
  Animation a(4, {.mode = BlendMode::average, .inbetweens = {{3, 1, 0.3}, {3, 2, 0.7}}});
  a.add_key(0.0, std::vector<double>{1.0, 0.0, 0.0, 0.0});
  a.add_key(3600.0, std::vector<double>{0.5, 0.0, 0.0, 3.0});
  const WeightTrack track = weight_track(a, 30.0);
  EXPECT_TRUE(track.resampled);
  EXPECT_GE(track.inbetween_keys, 1u);  // a corner on a sample needs no key of its own
  for (int i = 0; i <= 36000; ++i) {
    const double t = i / 10.0;
    const std::vector<double> want = target_weights(a.coefficients(t), 0), got = play(track, t);
    for (std::size_t j = 0; j < want.size(); ++j) ASSERT_NEAR(got[j], want[j], 40 * kResampleTolerance) << t;
  }
}

TEST(WeightTrack, StepTracksNeedNoCorners) {
  const WeightTrack track = weight_track(with_inbetweens(Interpolation::step), 30.0);
  EXPECT_EQ(track.inbetween_keys, 0u);
  EXPECT_EQ(track.times.size(), 4u);
  // The key at 1 s is target 3 itself; at 2.5 s (−0.2) the first segment extended.
  EXPECT_EQ(std::vector<double>(track.values.begin() + 3, track.values.begin() + 6), (std::vector<double>{0, 0, 1}));
  EXPECT_NEAR(track.values[6], -0.2 / 0.3, 1e-15);
}

}  // namespace
}  // namespace mm
