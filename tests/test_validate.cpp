#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "test_meshes.h"

namespace mm {
namespace {

TEST(Validate, OctahedronIsMorphable) {
  const MeshReport r = analyze(test::octahedron());
  EXPECT_EQ(r.num_edges, 12);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_GT(r.volume, 0.0);
  EXPECT_NEAR(r.volume, 4.0 / 3.0, 1e-12);
  EXPECT_TRUE(r.morphable());
  EXPECT_TRUE(r.warnings().empty());
}

TEST(Validate, TorusHasGenusOne) {
  const MeshReport r = analyze(test::grid_torus());
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.genus, 1);
  ASSERT_FALSE(r.morphable());
  EXPECT_EQ(r.blockers().front(), "genus 1: a spherical map needs genus 0");
  EXPECT_THROW(require_morphable(test::grid_torus(), "torus.off"), TopologyError);
  try {
    require_morphable(test::grid_torus(), "torus.off");
  } catch (const TopologyError& e) {
    EXPECT_STREQ(e.what(), "torus.off: genus 1: a spherical map needs genus 0");
  }
}

TEST(Validate, OpenMeshReportsBoundaryLoops) {
  TriMesh m = test::cube();
  m.triangles.erase(m.triangles.begin(), m.triangles.begin() + 2);  // remove the bottom face
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.boundary_edges, 4);
  EXPECT_EQ(r.boundary_loops, 1);
  EXPECT_EQ(r.genus, 0);
  EXPECT_FALSE(r.morphable());
  EXPECT_NE(r.blockers().front().find("open: 1 boundary loop"), std::string::npos);
}

TEST(Validate, NonManifoldEdgeAndVertex) {
  // Three triangles on one edge.
  TriMesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  EXPECT_EQ(analyze(fin).nonmanifold_edges, 1);
  EXPECT_FALSE(analyze(fin).morphable());

  // Two octahedra sharing one vertex: a bowtie vertex.
  TriMesh two = test::octahedron();
  TriMesh other = test::octahedron();
  for (Vec3& p : other.positions) p += Vec3(2, 0, 0);
  append(two, other);
  for (Tri& t : two.triangles)
    for (int& v : t)
      if (v == 7) v = 0;  // other's (-1,0,0)+2 = (1,0,0) = vertex 0
  remove_unused_vertices(two);
  const MeshReport r = analyze(two);
  EXPECT_EQ(r.nonmanifold_vertices, 1);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_FALSE(r.morphable());
}

TEST(Validate, TwoComponents) {
  TriMesh m = test::octahedron();
  TriMesh other = test::octahedron();
  for (Vec3& p : other.positions) p += Vec3(5, 0, 0);
  append(m, other);
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.blockers().front(), "2 connected components: a spherical map needs one");
}

TEST(Validate, NonFiniteAndInvalidIndices) {
  TriMesh m = test::octahedron();
  m.positions[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(analyze(m).nonfinite_vertices, 1);
  EXPECT_FALSE(analyze(m).morphable());
  EXPECT_NE(analyze(m).blockers().front().find("NaN"), std::string::npos);

  TriMesh bad = test::octahedron();
  bad.triangles[2][1] = 99;
  const MeshReport r = analyze(bad);
  EXPECT_EQ(r.invalid_faces, 1);
  EXPECT_NE(r.blockers().front().find("out of range"), std::string::npos);
  EXPECT_FALSE(orient_outward(bad));
}

TEST(Validate, EmptyMesh) {
  EXPECT_FALSE(analyze(TriMesh{}).morphable());
  EXPECT_EQ(analyze(TriMesh{}).blockers().front(), "empty: no vertices and no faces");
}

TEST(Validate, DegenerateDuplicateUnused) {
  TriMesh m = test::octahedron();
  m.positions.push_back({9, 9, 9});  // unused
  m.triangles.push_back(m.triangles[0]);
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.unused_vertices, 1);
  EXPECT_EQ(r.duplicate_faces, 1);

  TriMesh flat = test::octahedron();
  flat.positions[4] = {0.5, 0.5, 0.0};  // on the segment between vertices 0 and 2: face {0,2,4} is collinear
  EXPECT_EQ(analyze(flat).degenerate_faces, 1);
}

TEST(Validate, OrientOutwardFixesFlippedFaces) {
  TriMesh m = test::cube();
  for (Tri& t : m.triangles) std::swap(t[1], t[2]);  // all inward
  EXPECT_LT(analyze(m).volume, 0.0);
  EXPECT_FALSE(analyze(m).warnings().empty());
  std::swap(m.triangles[3][1], m.triangles[3][2]);  // and one inconsistent
  EXPECT_FALSE(analyze(m).consistently_oriented);
  ASSERT_TRUE(orient_outward(m));
  const MeshReport r = analyze(m);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.volume, 1.0, 1e-12);
}

TEST(Validate, PrepareMorphInputFlipsInwardFacesAndRefusesTheUnsuitable) {
  TriMesh inward = test::cube();
  for (Tri& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_TRUE(prepare_morph_input(inward, "inward"));
  EXPECT_NEAR(analyze(inward).volume, 1.0, 1e-12);
  TriMesh outward = test::cube();
  EXPECT_FALSE(prepare_morph_input(outward, "outward"));
  EXPECT_EQ(outward.triangles, test::cube().triangles);
  TriMesh torus = test::grid_torus();
  try {
    prepare_morph_input(torus, "torus");
    FAIL() << "a torus was accepted";
  } catch (const TopologyError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("torus: ", 0), 0u) << e.what();
  }
}

// A triangle soup: one vertex per corner.
TriMesh soup_of(const TriMesh& m) {
  TriMesh soup;
  for (const Tri& t : m.triangles) {
    const int n = soup.num_vertices();
    for (int v : t) soup.positions.push_back(m.positions[v]);
    soup.triangles.push_back({n, n + 1, n + 2});
  }
  return soup;
}

TEST(Validate, ATriangleSoupIsRefusedWithTheAdviceToWeld) {
  try {
    require_morphable(soup_of(test::cube()), "soup.obj");
    FAIL() << "a soup was accepted";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("welding its coincident vertices makes it usable: --weld 0"),
              std::string::npos)
        << e.what();
  }
  try {  // a torus stays a torus when welded: no advice
    require_morphable(soup_of(test::grid_torus()), "torus.obj");
    FAIL() << "a torus was accepted";
  } catch (const TopologyError& e) {
    EXPECT_EQ(std::string(e.what()).find("--weld"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mm
