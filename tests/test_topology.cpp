#include "multimorph/core/topology.h"

#include <gtest/gtest.h>

#include "multimorph/core/errors.h"
#include "test_meshes.h"

namespace mm {
namespace {

TEST(Topology, TwinsOfClosedMeshAreOpposite) {
  const TriMesh m = test::octahedron();
  const MeshTopology topo = build_topology(m);
  ASSERT_EQ(topo.edges.size(), 12u);
  for (int h = 0; h < 3 * m.num_faces(); ++h) {
    const int t = topo.twin[h];
    ASSERT_GE(t, 0);
    EXPECT_EQ(topo.twin[t], h);
    EXPECT_EQ(m.triangles[h / 3][h % 3], m.triangles[t / 3][(t + 1) % 3]);
    EXPECT_EQ(topo.halfedge_edge[h], topo.halfedge_edge[t]);
  }
  for (const Edge& e : topo.edges) {
    EXPECT_LT(e.v0, e.v1);
    EXPECT_EQ(e.num_faces, 2);
  }
}

TEST(Topology, VertexFacesListEveryCorner) {
  const TriMesh m = test::cube();
  const MeshTopology topo = build_topology(m);
  int total = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int i = topo.vertex_face_offsets[v]; i < topo.vertex_face_offsets[v + 1]; ++i, ++total) {
      const int c = topo.vertex_faces[i];
      EXPECT_EQ(m.triangles[c / 3][c % 3], v);
    }
  EXPECT_EQ(total, 3 * m.num_faces());
}

TEST(Topology, OutOfRangeIndexThrows) {
  TriMesh m = test::cube();
  m.triangles[0][0] = -1;
  EXPECT_THROW(build_topology(m), TopologyError);
}

TEST(Topology, ComponentsAndDisjointSets) {
  TriMesh m = test::cube();
  TriMesh other = test::octahedron();
  append(m, other);
  m.positions.push_back({0, 0, 0});  // unused
  std::vector<int> label;
  EXPECT_EQ(connected_components(m, label), 2);
  EXPECT_EQ(label[0], 0);
  EXPECT_EQ(label[8], 1);
  EXPECT_EQ(label.back(), -1);

  DisjointSets s(4);
  EXPECT_TRUE(s.unite(0, 3));
  EXPECT_FALSE(s.unite(3, 0));
  EXPECT_EQ(s.find(3), s.find(0));
  EXPECT_NE(s.find(1), s.find(0));
}

}  // namespace
}  // namespace mm
