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

}  // namespace
}  // namespace mm
