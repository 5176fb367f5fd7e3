#include "multimorph/core/normals.h"

#include <gtest/gtest.h>

#include "multimorph/core/errors.h"
#include "test_meshes.h"

namespace mm {
namespace {

TEST(Normals, FaceNormalsPointOutward) {
  const TriMesh m = test::octahedron();
  const auto fn = face_normals(m);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Tri& t = m.triangles[f];
    const Vec3 centroid = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    EXPECT_GT(fn[f].dot(centroid), 0.0);
    EXPECT_NEAR(fn[f].norm(), 1.0, 1e-12);
  }
}

TEST(Normals, VertexNormalsOfOctahedronAreRadial) {
  const TriMesh m = test::octahedron();
  const auto vn = vertex_normals(m);
  for (int v = 0; v < m.num_vertices(); ++v) EXPECT_NEAR((vn[v] - m.positions[v]).norm(), 0.0, 1e-12);
}

TEST(Normals, CreaseAngleKeepsCubeEdgesSharp) {
  const TriMesh m = test::cube();
  const auto fn = face_normals(m);
  // 30 degrees: every cube corner normal is its own face's normal.
  const auto sharp = corner_normals(m, 30.0);
  for (int c = 0; c < 3 * m.num_faces(); ++c) EXPECT_NEAR((sharp[c] - fn[c / 3]).norm(), 0.0, 1e-12);
  // 100 degrees: all corners of a vertex share one normal, the diagonal direction.
  const auto smooth = corner_normals(m, 100.0);
  for (int c = 0; c < 3 * m.num_faces(); ++c) {
    const Vec3 diag = (m.positions[m.triangles[c / 3][c % 3]] - Vec3(0.5, 0.5, 0.5)).normalized();
    EXPECT_NEAR((smooth[c] - diag).norm(), 0.0, 1e-12);
  }
}

TEST(Normals, GroupsIndexTheCornerNormals) {
  const TriMesh cube = test::cube();
  // 30 degrees: three groups per cube vertex (one per face direction); 100 degrees: one.
  EXPECT_EQ(corner_normal_groups(cube, 30.0).normals.size(), 3u * cube.num_vertices());
  EXPECT_EQ(corner_normal_groups(cube, 100.0).normals.size(), static_cast<size_t>(cube.num_vertices()));
  const TriMesh ico = test::icosphere(3);
  const CornerNormalGroups g = corner_normal_groups(ico, 30.0);
  EXPECT_EQ(g.normals.size(), static_cast<size_t>(ico.num_vertices()));  // smooth: one per vertex
  const std::vector<Vec3> corner = corner_normals(ico, 30.0);
  ASSERT_EQ(g.corner_group.size(), corner.size());
  for (size_t c = 0; c < corner.size(); ++c) {
    EXPECT_EQ(g.normals[g.corner_group[c]], corner[c]);
    EXPECT_NEAR((corner[c] - ico.positions[ico.triangles[c / 3][c % 3]].normalized()).norm(), 0.0, 0.02);
  }
  TriMesh bad = ico;
  bad.triangles[0][1] = ico.num_vertices();
  EXPECT_THROW((void)corner_normal_groups(bad), TopologyError);
}

}  // namespace
}  // namespace mm
