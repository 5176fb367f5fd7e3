#include "multimorph/core/weld.h"

#include <gtest/gtest.h>

#include "multimorph/core/validate.h"
#include "test_meshes.h"

namespace mm {
namespace {

// One vertex per corner, as an STL file stores it.
TriMesh unweld(const TriMesh& m, double jitter = 0.0) {
  TriMesh soup;
  unsigned seed = 12345;
  auto noise = [&] {
    seed = seed * 1103515245u + 12345u;
    return jitter * ((seed >> 8) / double(1 << 24) - 0.5);
  };
  for (const Tri& t : m.triangles) {
    const int base = soup.num_vertices();
    for (int v : t) soup.positions.push_back(m.positions[v] + Vec3(noise(), noise(), noise()));
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soup;
}

TEST(Weld, ExactDuplicatesRestoreTheClosedSurface) {
  TriMesh soup = unweld(test::cube());
  EXPECT_FALSE(analyze(soup).closed());
  const WeldResult r = weld_vertices(soup, 0.0);
  EXPECT_EQ(r.merged_vertices, 36 - 8);
  EXPECT_EQ(r.dropped_faces, 0);
  EXPECT_EQ(soup.num_vertices(), 8);
  EXPECT_TRUE(analyze(soup).morphable());
}

TEST(Weld, ToleranceIsRelativeToTheDiagonal) {
  TriMesh soup = unweld(test::octahedron(), 1e-7);
  TriMesh exact = soup;
  EXPECT_EQ(weld_vertices(exact, 0.0).merged_vertices, 0);  // jittered: nothing exactly equal
  TriMesh welded = soup;
  weld_vertices(welded, 1e-5);
  EXPECT_EQ(welded.num_vertices(), 6);
  EXPECT_TRUE(analyze(welded).morphable());

  // Same mesh scaled by 1000 welds the same way: the tolerance is relative.
  for (Vec3& p : soup.positions) p *= 1000.0;
  weld_vertices(soup, 1e-5);
  EXPECT_EQ(soup.num_vertices(), 6);
}

TEST(Weld, CollapsedFacesAreDroppedAndOrderKept) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1e-9, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 3}, {0, 2, 3}};
  const WeldResult r = weld_vertices(m, 1e-6);
  EXPECT_EQ(r.merged_vertices, 1);
  EXPECT_EQ(r.dropped_faces, 1);
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(m.positions[2], Vec3(0, 1, 0));
  ASSERT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.triangles[0], (Tri{0, 1, 2}));
}

}  // namespace
}  // namespace mm
