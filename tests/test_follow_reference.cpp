// follow_reference: a registered input's remesh vertices moved onto the points matched to the reference's.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/compat/follow_reference.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/measure/distance.h"
#include "test_meshes.h"

namespace mm {
namespace {

// An icosphere is its own sphere map (each vertex at its direction), so the input point at a map
// direction is known: the polyhedron's point along it.
struct Fixture {
  TriMesh input = test::icosphere(4);
  std::vector<Vec3> map = input.positions;
  SphereGrid grid = ico_grid(2);
  MappedSurface surface{&input, &map};
  SphereLocator locator{input.triangles, map};
  std::vector<Vec3> directions = grid.directions;
  std::vector<Vec3> positions = sample_surface(surface, locator, directions);
};

bool all_positive(const std::vector<Tri>& triangles, const std::vector<Vec3>& d) {
  for (const Tri& t : triangles)
    if (orientation_on_sphere(d[t[0]], d[t[1]], d[t[2]]) <= 0) return false;
  return true;
}

// The reference's remesh is the grid turned 4° (a slide of about half a grid edge): every vertex
// moves onto the input's point nearest its reference vertex; a pinned one stays.
TEST(FollowReference, MovesEachVertexOntoItsMatch) {
  Fixture s;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(4 * M_PI / 180, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3> reference;
  for (const Vec3& p : s.positions) reference.push_back(turn * p);
  std::vector<char> pinned(s.directions.size(), 0);
  pinned[7] = 1;
  const Vec3 kept = s.positions[7];
  const FollowReport r = follow_reference(s.surface, s.locator, s.grid.triangles, s.input.positions, reference, 0.05,
                                          0.05, s.directions, s.positions, pinned);
  EXPECT_EQ(r.matched, static_cast<int>(s.directions.size()) - 1);
  EXPECT_EQ(r.reached, r.matched);
  EXPECT_TRUE(all_positive(s.grid.triangles, s.directions));
  EXPECT_EQ(s.positions[7], kept);
  const ClosestPointQuery query(s.input);
  for (size_t v = 0; v < reference.size(); ++v) {
    if (v == 7) continue;
    ASSERT_NEAR((s.positions[v] - query.closest(reference[v]).point).norm(), 0.0, 1e-9) << v;
  }
}

// A reference further from the input than `max_distance` matches nothing, and nothing moves.
TEST(FollowReference, FarMatchesAreNone) {
  Fixture s;
  std::vector<Vec3> reference;
  for (const Vec3& p : s.positions) reference.push_back(1.2 * p);
  const std::vector<Vec3> before = s.positions;
  const FollowReport r = follow_reference(s.surface, s.locator, s.grid.triangles, s.input.positions, reference, 0.05,
                                          0.05, s.directions, s.positions);
  EXPECT_EQ(r.matched, 0);
  EXPECT_EQ(s.positions, before);
}

// A match is taken by distance alone: where the placed input crumples (every third vertex slid 6°
// round the pole, more than a grid edge, so that many placed faces turn inward), each reference
// vertex still gets its nearest placed point, and the grid stays valid.
TEST(FollowReference, CrumpledPlacedFacesStillMatch) {
  Fixture s;
  std::vector<Vec3> placed = s.input.positions;
  for (size_t v = 0; v < placed.size(); v += 3)
    placed[v] = Eigen::AngleAxisd(6 * M_PI / 180, Vec3::UnitZ()) * placed[v];
  int inward = 0;
  for (const Tri& t : s.input.triangles)
    inward += (placed[t[1]] - placed[t[0]]).cross(placed[t[2]] - placed[t[0]]).dot(placed[t[0]]) < 0;
  ASSERT_GT(inward, 100);
  const std::vector<Vec3> reference = s.positions;
  const FollowReport r = follow_reference(s.surface, s.locator, s.grid.triangles, placed, reference, 0.05, 0.05,
                                          s.directions, s.positions);
  EXPECT_EQ(r.matched, static_cast<int>(s.directions.size()));
  EXPECT_TRUE(all_positive(s.grid.triangles, s.directions));
}

// Targets that cannot all be met (half the vertices turned 40° the other way round the pole, a
// shear across many grid edges) are met as far as the grid stays a valid triangulation.
TEST(FollowReference, NeverFlipsAGridTriangle) {
  Fixture s;
  std::vector<Vec3> reference;
  for (const Vec3& p : s.positions) {
    const double angle = (p.z() > 0 ? 40 : -40) * M_PI / 180;
    reference.push_back(Eigen::AngleAxisd(angle, Vec3::UnitZ()) * p);
  }
  const FollowReport r = follow_reference(s.surface, s.locator, s.grid.triangles, s.input.positions, reference, 0.05,
                                          0.05, s.directions, s.positions);
  EXPECT_GT(r.matched, 0);
  EXPECT_LT(r.reached, r.matched);
  EXPECT_TRUE(all_positive(s.grid.triangles, s.directions));
}

// The rounds move one independent set at a time, its vertices in parallel: every vertex is in one
// set, no face has two corners in one set, and the moves come out the same on one thread or many.
TEST(FollowReference, IndependentSetsShareNoFace) {
  const SphereGrid grid = ico_grid(3);
  const int nv = static_cast<int>(grid.directions.size());
  const auto sets = detail::independent_sets(grid.triangles, detail::faces_at_vertices(grid.triangles, nv));
  std::vector<int> set_of(nv, -1);
  for (size_t k = 0; k < sets.size(); ++k)
    for (int v : sets[k]) {
      ASSERT_EQ(set_of[v], -1) << v;
      set_of[v] = static_cast<int>(k);
    }
  for (int v = 0; v < nv; ++v) ASSERT_GE(set_of[v], 0) << v;
  for (const Tri& t : grid.triangles) {
    EXPECT_NE(set_of[t[0]], set_of[t[1]]);
    EXPECT_NE(set_of[t[1]], set_of[t[2]]);
    EXPECT_NE(set_of[t[2]], set_of[t[0]]);
  }
  EXPECT_LE(sets.size(), 8u);  // valence 5 and 6: a greedy colouring needs few sets
}

TEST(FollowReference, TheMovesDoNotDependOnTheThreads) {
  const auto follow = [](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Fixture s;
    s.grid = ico_grid(4);
    s.directions = s.grid.directions;
    s.positions = sample_surface(s.surface, s.locator, s.directions);
    std::vector<Vec3> reference;
    for (const Vec3& p : s.positions)
      reference.push_back(Eigen::AngleAxisd((p.z() > 0 ? 20 : -20) * M_PI / 180, Vec3::UnitZ()) * p);
    const FollowReport r = follow_reference(s.surface, s.locator, s.grid.triangles, s.input.positions, reference, 0.05,
                                            0.05, s.directions, s.positions);
    EXPECT_LT(r.reached, r.matched);  // blocked vertices: the order of the moves matters
    return s.directions;
  };
  EXPECT_EQ(follow(1), follow(4));
}

}  // namespace
}  // namespace mm
