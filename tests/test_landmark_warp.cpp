#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "multimorph/compat/landmark_warp.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

int flips(const std::vector<Tri>& tris, const std::vector<Vec3>& d) {
  int n = 0;
  for (const Tri& t : tris) n += orientation_on_sphere(d[t[0]], d[t[1]], d[t[2]]) <= 0;
  return n;
}

// `count` distinct vertices of the grid spread over the sphere, and a target for each: its direction
// turned about a random axis by up to `spread` radians.
struct Case {
  std::vector<int> landmarks;
  std::vector<Vec3> targets;
};
Case random_case(const SphereGrid& g, int count, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(g.directions.size()) - 1);
  std::normal_distribution<double> normal;
  Case c;
  while (static_cast<int>(c.landmarks.size()) < count) {
    const int v = vertex(rng);
    bool far = true;  // keep landmarks a few grid edges apart, as real ones are
    for (int w : c.landmarks) far = far && (g.directions[w] - g.directions[v]).norm() > 0.15;
    if (!far) continue;
    const Vec3 axis = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    c.landmarks.push_back(v);
    c.targets.push_back(Eigen::AngleAxisd(spread * std::uniform_real_distribution<>(0.3, 1.0)(rng), axis) *
                        g.directions[v]);
  }
  return c;
}

void expect_exact(const SphereGrid& g, const Case& c, const LandmarkWarp& w) {
  EXPECT_TRUE(w.exact) << "largest miss " << w.max_error << " rad after " << w.steps << " steps";
  for (size_t k = 0; k < c.landmarks.size(); ++k) EXPECT_EQ(w.directions[c.landmarks[k]], c.targets[k]) << k;
  EXPECT_EQ(flips(g.triangles, w.directions), 0);
  for (const Vec3& d : w.directions) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
}

TEST(LandmarkWarp, MeetsOneToTwentyLandmarksExactlyAndStaysBijective) {
  const SphereGrid g = ico_grid(4);
  for (int count : {1, 3, 8, 20}) {
    SCOPED_TRACE(count);
    const Case c = random_case(g, count, 0.25, 7 + count);
    const LandmarkWarp w = warp_to_landmarks(g.mesh(), g.directions, c.landmarks, c.targets);
    expect_exact(g, c, w);
    EXPECT_GT(w.max_distortion, 1.0);
  }
}

// Far from the landmarks the map does not move: the warp is local where the landmarks are close
// to their targets.
TEST(LandmarkWarp, LeavesTheMapAloneFarFromTheLandmarks) {
  const SphereGrid g = ico_grid(4);
  const int v = 0;
  const Vec3 target = Eigen::AngleAxisd(0.05, g.directions[v].unitOrthogonal()) * g.directions[v];
  const LandmarkWarp w = warp_to_landmarks(g.mesh(), g.directions, {v}, {target});
  EXPECT_TRUE(w.exact);
  int unmoved = 0;
  for (size_t x = 0; x < g.directions.size(); ++x)
    if (g.directions[x].dot(g.directions[v]) < 0) unmoved += w.directions[x] == g.directions[x];
  EXPECT_GT(unmoved, 0.9 * g.directions.size() / 2);  // the far hemisphere stays put
}

// Two landmarks that swap places (left and right hands swapped) while two others stay: met
// exactly, with a large distortion to say so.
TEST(LandmarkWarp, SwappedLandmarksAreMetWithALargeDistortion) {
  const SphereGrid g = ico_grid(4);
  Case c = random_case(g, 4, 0.0, 3);     // four landmarks that stay where they are...
  std::swap(c.targets[0], c.targets[1]);  // ... but the first two swap places
  const LandmarkWarp w = warp_to_landmarks(g.mesh(), g.directions, c.landmarks, c.targets);
  expect_exact(g, c, w);
  EXPECT_GT(w.max_distortion, 10.0);
  EXPECT_GT(w.relaxations, 0);
}

TEST(LandmarkWarp, RefusesBadLandmarks) {
  const SphereGrid g = ico_grid(2);
  const Vec3 t = g.directions[5];
  EXPECT_THROW((void)warp_to_landmarks(g.mesh(), g.directions, {1, 2}, {t}), InvalidInput);
  EXPECT_THROW((void)warp_to_landmarks(g.mesh(), g.directions, {-1}, {t}), InvalidInput);
  EXPECT_THROW((void)warp_to_landmarks(g.mesh(), g.directions, {1, 1}, {t, g.directions[6]}), InvalidInput);
  EXPECT_THROW((void)warp_to_landmarks(g.mesh(), g.directions, {1, 2}, {t, t}), InvalidInput);
  EXPECT_THROW((void)warp_to_landmarks(g.mesh(), g.directions, {1}, {2 * t}), InvalidInput);
}

}  // namespace
}  // namespace mm
