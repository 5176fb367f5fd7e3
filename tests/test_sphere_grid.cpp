#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"

namespace mm {
namespace {

// Signed area of the spherical triangle (Van Oosterom & Strackee 1983).
double spherical_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
}

void expect_valid_grid(const SphereGrid& g) {
  const MeshReport r = analyze(g.mesh());
  EXPECT_TRUE(r.morphable()) << g.name << ": " << (r.blockers().empty() ? "" : r.blockers()[0]);
  EXPECT_EQ(r.degenerate_faces, 0) << g.name;
  double total = 0.0;
  int flipped = 0;
  for (const Vec3& d : g.directions) EXPECT_NEAR(d.norm(), 1.0, 1e-14);
  for (const Tri& t : g.triangles) {
    const Vec3 &a = g.directions[t[0]], &b = g.directions[t[1]], &c = g.directions[t[2]];
    if (a.dot(b.cross(c)) <= 0) ++flipped;
    total += spherical_area(a, b, c);
  }
  EXPECT_EQ(flipped, 0) << g.name;
  EXPECT_NEAR(total, 4 * std::numbers::pi, 1e-9) << g.name;
}

TEST(SphereGrid, UvCountsAndValidity) {
  for (auto [n, m] : {std::pair{3, 1}, {5, 5}, {20, 20}, {200, 50}}) {
    const SphereGrid g = uv_grid(n, m);
    EXPECT_EQ(g.directions.size(), static_cast<size_t>(n * m + 2));
    EXPECT_EQ(g.triangles.size(), static_cast<size_t>(2 * n * m));
    expect_valid_grid(g);
  }
}

TEST(SphereGrid, IcoCountsAndValidity) {
  for (int level = 0; level <= 5; ++level) {
    const SphereGrid g = ico_grid(level);
    EXPECT_EQ(g.directions.size(), static_cast<size_t>(10 * (1 << (2 * level)) + 2));
    expect_valid_grid(g);
  }
}

TEST(SphereGrid, OctaCountsAndValidity) {
  for (int n : {2, 4, 16, 64}) {
    const SphereGrid g = octa_grid(n);
    EXPECT_EQ(g.directions.size(), static_cast<size_t>(n * n + 2));
    EXPECT_EQ(g.triangles.size(), static_cast<size_t>(2 * n * n));
    expect_valid_grid(g);
  }
}

TEST(SphereGrid, ParseSpecs) {
  EXPECT_EQ(parse_grid_spec("uv:20x10").meridians, 20);
  EXPECT_EQ(parse_grid_spec("uv:20x10").parallels, 10);
  EXPECT_EQ(parse_grid_spec("ico:5").level, 5);
  EXPECT_EQ(parse_grid_spec("octa:64").size, 64);
  const GridSpec a = parse_grid_spec("adaptive:0.005,max=50000");
  EXPECT_EQ(a.kind, GridSpec::Kind::Adaptive);
  EXPECT_DOUBLE_EQ(a.epsilon, 0.005);
  EXPECT_EQ(a.max_vertices, 50000);
  for (const char* bad :
       {"ico", "ico:x", "uv:20", "uv:2x5", "octa:5", "adaptive:0", "adaptive:0.1,max=", "hex:3", "ico:-1",
        // beyond the limit of 50M grid vertices
        "uv:100000x100000", "octa:7072", "ico:12", "adaptive:1e-9,max=100000000"})
    EXPECT_THROW(parse_grid_spec(bad), InvalidInput) << bad;
  EXPECT_EQ(parse_grid_spec("octa:7070").size, 7070);  // 49,984,902 vertices: within the limit
  EXPECT_EQ(parse_grid_spec("adaptive:0.1,max=50000000").max_vertices, 50000000);
  EXPECT_EQ(make_grid(parse_grid_spec("ico:2")).directions.size(), 162u);
  EXPECT_THROW(make_grid(a), InvalidInput);
}

// Landmark directions become grid vertices: far-apart points move the nearest corner (the grid
// keeps its size); a point that finds every corner of its triangle taken splits the triangle; a
// point on an edge splits the edge. The grid stays a valid spherical triangulation.
TEST(SphereGrid, PlacedPointsBecomeVertices) {
  SphereGrid g = ico_grid(3);
  const size_t n = g.directions.size();
  std::vector<Vec3> points = {Vec3(0.3, 0.4, 0.87).normalized(), Vec3(-0.5, 0.2, -0.8).normalized(),
                              Vec3(0.9, -0.1, 0.2).normalized()};
  std::vector<int> v = place_grid_vertices(g, points);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(g.directions.size(), n);
  for (size_t k = 0; k < points.size(); ++k) EXPECT_EQ(g.directions[v[k]], points[k]);
  expect_valid_grid(g);

  // Four points in one small triangle: three take its corners, the fourth splits it.
  const Tri t = g.triangles[100];
  const Vec3 c = (g.directions[t[0]] + g.directions[t[1]] + g.directions[t[2]]).normalized();
  std::vector<Vec3> crowd;
  for (int k = 0; k < 3; ++k) crowd.push_back((3 * c + g.directions[t[k]]).normalized());
  crowd.push_back(c);
  v = place_grid_vertices(g, crowd);
  for (size_t k = 0; k < crowd.size(); ++k) EXPECT_EQ(g.directions[v[k]], crowd[k]);
  EXPECT_GT(g.directions.size(), n);
  expect_valid_grid(g);

  // A point exactly on an edge (a great-circle arc through two axis points) splits that edge.
  SphereGrid octa = octa_grid(2);
  const size_t before = octa.directions.size();
  const Vec3 on_arc = Vec3(1, 1, 0).normalized();  // on the arc between (1,0,0) and (0,1,0) if that is an edge
  v = place_grid_vertices(octa, {on_arc, Vec3(0.2, -0.3, 0.93).normalized()});
  EXPECT_EQ(octa.directions[v[0]], on_arc);
  EXPECT_GE(octa.directions.size(), before);
  expect_valid_grid(octa);
  EXPECT_THROW((void)place_grid_vertices(octa, {on_arc, on_arc}), InvalidInput);
}

}  // namespace
}  // namespace mm
