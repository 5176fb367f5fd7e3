// Baking curved animation paths into glTF's straight lines (anim/bake.h): the track played the
// way a glTF client plays it (LINEAR weights between keys, base + Σ weight × delta) against the
// true path, at many more times than the bake checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "multimorph/anim/bake.h"
#include "multimorph/core/errors.h"
#include "rigid_shapes.h"

namespace mm {
namespace {

using namespace mm::test;

// What a glTF client shows at t: the track's weights interpolated (LINEAR or STEP) and the morph
// targets (objects 1..N−1 relative to object 0) added to the mesh.
std::vector<Vec3> play(const CompatibleSet& objects, const WeightTrack& track, double t) {
  const std::size_t m = static_cast<std::size_t>(track.objects - 1);
  const auto& times = track.times;
  std::size_t k = 0;
  while (k + 2 < times.size() && t >= times[k + 1]) ++k;
  const double s = track.interpolation == Interpolation::step
                       ? (t >= times[k + 1] ? 1.0 : 0.0)
                       : std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
  std::vector<Vec3> out = objects.shapes[0];
  for (std::size_t j = 0; j < m; ++j) {
    const double g = (1 - s) * track.values[k * m + j] + s * track.values[(k + 1) * m + j];
    if (g == 0) continue;
    for (std::size_t v = 0; v < out.size(); ++v) out[v] += g * (objects.shapes[j + 1][v] - objects.shapes[0][v]);
  }
  return out;
}

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double worst = 0;
  for (std::size_t v = 0; v < a.size(); ++v) worst = std::max(worst, (a[v] - b[v]).norm());
  return worst;
}

// The largest distance, a fraction of the base's diagonal, between the played glTF and the true
// path at `count` even times (none of them the bake's own check times, in general).
double played_distance(const CompatibleSet& set, const Animation& a, const GltfAnimation& g, int count) {
  const PreparedBlend truth(set, a.blend_options());
  const CompatibleSet& objects = g.set ? *g.set : set;
  double worst = 0;
  for (int i = 0; i <= count; ++i) {
    const double t = a.start_time() + (a.end_time() - a.start_time()) * i / count;
    worst = std::max(worst, max_distance(play(objects, g.track, t), truth.positions(a.evaluate(t))));
  }
  return worst / bounding_box(set.mesh(a.blend_options().base)).diagonal();
}

// A tube and its copy turned by 90° about z, keyed 0 → 1 → 0.3 over 1.5 s, rigid.
struct TurnCase {
  CompatibleSet set = set_of({tube(21, 12), turned(tube(21, 12), 90)});
  Animation animation{2, {.method = BlendMethod::rigid}};
  TurnCase() {
    animation.add_key(0, std::vector<double>{0, 0});
    animation.add_key(1, std::vector<double>{0, 1});
    animation.add_key(1.5, std::vector<double>{0, 0.3});
  }
};

TEST(Bake, TheDefaultRigidBakeStaysWithinATenthOfAPercentAndReportsItsDistance) {
  const TurnCase c;
  ASSERT_TRUE(needs_bake(c.animation));
  const GltfAnimation g = gltf_animation(c.set, c.animation);
  ASSERT_TRUE(g.bake && g.set);
  const BakeReport& r = *g.bake;
  EXPECT_TRUE(r.adaptive);
  EXPECT_FALSE(r.capped);
  EXPECT_GT(r.samples, 3u);  // a 90° turn is no straight line
  EXPECT_LE(r.distance, 1e-3);
  EXPECT_GT(r.distance, 1e-5);
  EXPECT_EQ(g.set->num_objects(), static_cast<int>(r.samples) + 1);
  EXPECT_EQ(g.track.times.size(), r.samples);
  EXPECT_EQ(g.track.interpolation, Interpolation::linear);
  // Every key is a sample.
  for (double key : {0.0, 1.0, 1.5})
    EXPECT_NE(std::find(g.track.times.begin(), g.track.times.end(), key), g.track.times.end()) << key;
  // Played at 601 times (every 2.5 ms) the glTF stays within what the report says (+1 % for the
  // times between its check points) and within 0.1 %.
  const double played = played_distance(c.set, c.animation, g, 600);
  std::printf("90 deg turn, default bake: %zu samples, reported %.4f %%, played at 601 times %.4f %% of the diagonal\n",
              r.samples, 100 * r.distance, 100 * played);
  EXPECT_LE(played, 1.01 * r.distance + 1e-12);
  EXPECT_LE(played, 1e-3);
  // Exact at the samples: the played shape is the rigid blend there.
  const PreparedBlend truth(c.set, c.animation.blend_options());
  const double diagonal = r.diagonal;
  for (double t : g.track.times)
    EXPECT_LT(max_distance(play(*g.set, g.track, t), truth.positions(c.animation.evaluate(t))), 1e-12 * diagonal) << t;
  // The mesh's own positions are the base's geometry.
  EXPECT_EQ(g.set->shapes[0], c.set.shapes[0]);
}

TEST(Bake, FewerSamplesAreFartherAndTheReportMeasuresThem) {
  const TurnCase c;
  const GltfAnimation by_default = gltf_animation(c.set, c.animation);
  double previous = 1.0;
  for (int k : {1, 2, 8}) {
    const GltfAnimation g = gltf_animation(c.set, c.animation, {.bake = {.samples_per_interval = k}});
    ASSERT_TRUE(g.bake);
    EXPECT_FALSE(g.bake->adaptive);
    EXPECT_EQ(g.bake->samples, static_cast<std::size_t>(2 * k + 1));
    const double played = played_distance(c.set, c.animation, g, 600);
    std::printf("90 deg turn, --bake %d: reported %.4f %%, played %.4f %%\n", k, 100 * g.bake->distance, 100 * played);
    EXPECT_LE(played, 1.01 * g.bake->distance + 1e-12) << k;
    EXPECT_LT(g.bake->distance, previous) << k;
    previous = g.bake->distance;
    if (k == 1) {
      // The keys alone: the straight line between the key shapes, far beyond the default.
      EXPECT_GT(g.bake->distance, 10 * by_default.bake->distance);
      EXPECT_GT(g.bake->distance, 1e-2);
    }
  }
  // A finer tolerance takes more samples.
  const GltfAnimation fine = gltf_animation(c.set, c.animation, {.bake = {.tolerance = 1e-4}});
  EXPECT_GT(fine.bake->samples, by_default.bake->samples);
  EXPECT_LE(fine.bake->distance, 1e-4);
  // The cap stops the refinement and says so.
  const GltfAnimation capped = gltf_animation(c.set, c.animation, {.bake = {.max_samples = 4}});
  EXPECT_TRUE(capped.bake->capped);
  EXPECT_EQ(capped.bake->samples, 4u);
  EXPECT_GT(capped.bake->distance, 1e-3);
}

TEST(Bake, AStepRigidAnimationIsItsKeysExactly) {
  TurnCase c;
  c.animation.set_interpolation(Interpolation::step);
  const GltfAnimation g = gltf_animation(c.set, c.animation);
  ASSERT_TRUE(g.bake && g.set);
  EXPECT_EQ(g.bake->samples, 3u);
  EXPECT_EQ(g.track.interpolation, Interpolation::step);
  EXPECT_LT(played_distance(c.set, c.animation, g, 150), 1e-12);
}

// A linear blend with a smooth in-between path: the samples are weight vectors of the set's own
// objects, played as glTF interpolates them.
TEST(Bake, ASmoothInbetweenPathIsBakedAsWeightKeys) {
  const TriMesh t = tube(21, 12);
  const CompatibleSet set = set_of({t, knight(t, 90), knight(t, 30), knight(t, 60)});
  Animation a(
      4, {.interpolation = Interpolation::cubic,
          .inbetweens = {{.target = 1, .object = 2, .weight = 1.0 / 3}, {.target = 1, .object = 3, .weight = 2.0 / 3}},
          .inbetween_path = InbetweenPath::smooth});
  a.add_key(0, std::vector<double>{0, 0, 0, 0});
  a.add_key(1, std::vector<double>{0, 1, 0, 0});
  a.add_key(2, std::vector<double>{0, 0.5, 0, 0});
  ASSERT_TRUE(needs_bake(a));
  EXPECT_THROW((void)weight_track(a), InvalidInput);
  const GltfAnimation g = gltf_animation(set, a);
  ASSERT_TRUE(g.bake);
  EXPECT_FALSE(g.set);  // the set's own objects
  EXPECT_EQ(g.track.objects, 4);
  EXPECT_LE(g.bake->distance, 1e-3);
  const double played = played_distance(set, a, g, 400);
  std::printf("knight, smooth path through 30 and 60 deg, cubic keys: %zu samples, reported %.4f %%, played %.4f %%\n",
              g.bake->samples, 100 * g.bake->distance, 100 * played);
  EXPECT_LE(played, 1.01 * g.bake->distance + 1e-12);
  // Step keys need none: each key's weights map through the path exactly.
  a.set_interpolation(Interpolation::step);
  EXPECT_FALSE(needs_bake(a));
  EXPECT_FALSE(gltf_animation(set, a).bake);
}

TEST(Bake, AnAnimationGltfPlaysExactlyIsNotBaked) {
  TurnCase c;
  c.animation.set_method(BlendMethod::linear);
  EXPECT_FALSE(needs_bake(c.animation));
  const GltfAnimation g = gltf_animation(c.set, c.animation);
  EXPECT_FALSE(g.bake);
  EXPECT_FALSE(g.set);
  EXPECT_EQ(g.track.times, weight_track(c.animation).times);
  EXPECT_EQ(g.track.values, weight_track(c.animation).values);
}

TEST(Bake, BadOptionsAreRefused) {
  TurnCase c;
  EXPECT_THROW((void)gltf_animation(c.set, c.animation, {.bake = {.samples_per_interval = -1}}), InvalidInput);
  EXPECT_THROW((void)gltf_animation(c.set, c.animation, {.bake = {.tolerance = 0}}), InvalidInput);
  EXPECT_THROW((void)gltf_animation(c.set, c.animation, {.bake = {.samples_per_interval = 600}}), InvalidInput);
  Animation linear = c.animation;
  linear.set_method(BlendMethod::linear);
  EXPECT_THROW((void)gltf_animation(c.set, linear, {.bake = {.samples_per_interval = 4}}), InvalidInput);
  Animation step = c.animation;
  step.set_interpolation(Interpolation::step);
  EXPECT_THROW((void)gltf_animation(c.set, step, {.bake = {.samples_per_interval = 4}}), InvalidInput);
  Animation one_key(2, {.method = BlendMethod::rigid});
  one_key.add_key(0, std::vector<double>{0, 1});
  EXPECT_THROW((void)gltf_animation(c.set, one_key), InvalidInput);
  EXPECT_THROW((void)weight_track(c.animation), InvalidInput);  // rigid: only a bake plays it
}

}  // namespace
}  // namespace mm
