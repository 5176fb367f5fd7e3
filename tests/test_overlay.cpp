#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/overlay.h"
#include "multimorph/compat/simplify.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/topology.h"
#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"
#include "multimorph/param/sphere_map.h"
#include "multimorph/shapes/shapes.h"
#include "test_meshes.h"

namespace mm {
namespace {

MappedShapes mapped(const TriMesh& m) { return {m.triangles, sphere_map(m).directions, {m.positions}}; }

// Total length of the edges whose dihedral angle exceeds `deg`.
double sharp_edge_length(const TriMesh& m, double deg) {
  const MeshTopology topo = build_topology(m);
  const auto n = face_normals(m);
  double length = 0;
  for (const Edge& e : topo.edges) {
    const int h = e.halfedge, t = topo.twin[h];
    if (t < 0) continue;
    if (n[h / 3].dot(n[t / 3]) < std::cos(deg * 3.14159265358979323846 / 180))
      length += (m.positions[e.v0] - m.positions[e.v1]).norm();
  }
  return length;
}

// The output in the shape of `input` reproduces it: same surface, area, volume, sharp edges.
void expect_reproduces(const TriMesh& output, const TriMesh& input, const std::string& what) {
  const MeshReport r = analyze(output);
  EXPECT_TRUE(r.morphable()) << what;
  EXPECT_EQ(r.degenerate_faces, 0) << what;
  const double diag = bounding_box(input).diagonal();
  EXPECT_LT(surface_distance(output, input, {.face_samples = 20000}).hausdorff(), 1e-9 * diag) << what;
  EXPECT_NEAR(surface_area(output), surface_area(input), 1e-9 * surface_area(input)) << what;
  EXPECT_NEAR(signed_volume(output), signed_volume(input), 1e-9 * std::abs(signed_volume(input))) << what;
  EXPECT_NEAR(sharp_edge_length(output, 30), sharp_edge_length(input, 30), 1e-9 * diag) << what;
}

TEST(Overlay, TwoShapesAreReproducedExactly) {
  const TriMesh cube = make_shape("cube", {.resolution = 6});
  const TriMesh cylinder = make_shape("cylinder", {.resolution = 8});
  OverlayStats stats;
  const MappedShapes s = overlay(mapped(cube), mapped(cylinder), &stats);
  ASSERT_EQ(s.shapes.size(), 2u);
  EXPECT_EQ(static_cast<int>(s.directions.size()), cube.num_vertices() + cylinder.num_vertices() + stats.crossings);
  EXPECT_GT(stats.crossings, 0);
  EXPECT_EQ(s.triangles.size(), 2 * s.directions.size() - 4);  // closed genus 0, all triangles
  for (const Tri& t : s.triangles)                             // the supermesh is a sphere map itself
    EXPECT_GT(s.directions[t[0]].dot(s.directions[t[1]].cross(s.directions[t[2]])), 0);
  expect_reproduces({s.shapes[0], s.triangles}, cube, "cube");
  expect_reproduces({s.shapes[1], s.triangles}, cylinder, "cylinder");
  EXPECT_GT(sharp_edge_length(cube, 30), 11.9);  // the test means something: the cube has its 12 edges
}

// Identical maps: every vertex of B on a vertex of A, every arc shared. The symbolic perturbation
// must still give a valid closed subdivision that reproduces the shape.
TEST(Overlay, IdenticalMapsAreResolvedByThePerturbation) {
  const TriMesh octa = test::octahedron();
  const MappedShapes m{octa.triangles, octa.positions, {octa.positions}};
  OverlayStats stats;
  const MappedShapes s = overlay(m, m, &stats);
  EXPECT_GT(stats.degenerate_tests, 0);
  EXPECT_EQ(s.triangles.size(), 2 * s.directions.size() - 4);
  for (int i = 0; i < 2; ++i) {
    const TriMesh out{s.shapes[i], s.triangles};
    const MeshReport r = analyze(out);
    EXPECT_TRUE(r.closed() && r.manifold() && r.genus == 0 && r.components == 1);
    EXPECT_NEAR(surface_area(out), surface_area(octa), 1e-12);
    EXPECT_NEAR(signed_volume(out), signed_volume(octa), 1e-12);
  }
}

// A map vertex exactly on an arc of the other map, and arcs through vertices: an octahedron
// against the same octahedron turned 45 degrees about z (its equator vertices land on arcs'
// great circles, the poles coincide).
TEST(Overlay, VertexOnArcDegeneracies) {
  const TriMesh octa = test::octahedron();
  TriMesh turned = octa;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(3.14159265358979323846 / 4, Vec3::UnitZ()).toRotationMatrix();
  for (Vec3& p : turned.positions) p = r * p;
  OverlayStats stats;
  const MappedShapes s = overlay({octa.triangles, octa.positions, {octa.positions}},
                                 {turned.triangles, turned.positions, {turned.positions}}, &stats);
  EXPECT_GT(stats.degenerate_tests, 0);
  EXPECT_EQ(s.triangles.size(), 2 * s.directions.size() - 4);
  EXPECT_TRUE(analyze(TriMesh{s.shapes[0], s.triangles}).morphable());
  EXPECT_NEAR(signed_volume(TriMesh{s.shapes[1], s.triangles}), signed_volume(turned), 1e-12);
}

// A map that is not a valid spherical triangulation (two vertices swapped: folded triangles) is
// reported as a failure of the pair that found it, so that compat can name the inputs.
TEST(Overlay, AnInvalidMapNamesThePairThatFoundIt) {
  const TriMesh octa = test::octahedron();
  std::vector<Vec3> folded = octa.positions;
  std::swap(folded[0], folded[2]);
  const std::vector<MappedShapes> maps = {{octa.triangles, octa.positions, {octa.positions}},
                                          {octa.triangles, folded, {octa.positions}}};
  try {
    (void)overlay(maps);
    ADD_FAILURE() << "no error for a folded map";
  } catch (const OverlayPairError& e) {
    EXPECT_EQ(e.first, 0);
    EXPECT_EQ(e.second, 1);
  }
}

// Four maps, three of them one octahedron and the fourth turned 45 degrees: coincident vertices,
// shared arcs and three arcs on one great circle, which only the perturbation's third-order term
// orders. The arrangement is still a valid closed subdivision that reproduces every shape.
TEST(Overlay, ThreeCopiesOfAMapAndATurnedOne) {
  const TriMesh octa = test::octahedron();
  TriMesh turned = octa;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(3.14159265358979323846 / 4, Vec3::UnitZ()).toRotationMatrix();
  for (Vec3& p : turned.positions) p = r * p;
  const MappedShapes m{octa.triangles, octa.positions, {octa.positions}};
  const std::vector<MappedShapes> maps = {m, m, {turned.triangles, turned.positions, {turned.positions}}, m};
  OverlayStats stats;
  const MappedShapes s = overlay(maps, OverlaySchedule::direct, &stats);
  EXPECT_GT(stats.degenerate_tests, 0);
  EXPECT_EQ(static_cast<int>(s.directions.size()), 4 * octa.num_vertices() + stats.crossings);
  EXPECT_EQ(s.triangles.size(), 2 * s.directions.size() - 4);
  ASSERT_EQ(s.shapes.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const TriMesh out{s.shapes[i], s.triangles};
    const MeshReport rep = analyze(out);
    EXPECT_TRUE(rep.closed() && rep.manifold() && rep.genus == 0 && rep.components == 1) << i;
    EXPECT_NEAR(surface_area(out), surface_area(octa), 1e-12) << i;
    EXPECT_NEAR(signed_volume(out), signed_volume(octa), 1e-12) << i;
  }
}

// The direct overlay and the pairwise schedule build the same arrangement: the same vertices and
// triangles, not only the same counts — the order of the crossings along an edge must not depend
// on the order they were merged in (the three-map order test is a consistent total order).
TEST(Overlay, DirectAndPairwiseSchedulesAgree) {
  const std::vector<std::string> names = {"cube", "cylinder", "cone", "bowling_pin", "capsule"};
  std::vector<MappedShapes> maps;
  for (const TriMesh& m : test::built_in_shapes(names, 5)) maps.push_back(mapped(m));
  OverlayStats direct_stats, pairwise_stats;
  const MappedShapes direct = overlay(maps, OverlaySchedule::direct, &direct_stats);
  const MappedShapes pairwise = overlay(maps, OverlaySchedule::pairwise, &pairwise_stats);
  ASSERT_EQ(pairwise_stats.passes.size(), 3u);  // 5 -> 3 -> 2 -> 1, the odd one carried
  EXPECT_EQ(pairwise_stats.passes[0].merges, 2);
  ASSERT_EQ(direct_stats.passes.size(), 1u);
  EXPECT_EQ(direct_stats.passes[0].vertices, std::vector<int>{static_cast<int>(direct.directions.size())});
  EXPECT_EQ(pairwise_stats.passes.back().vertices, direct_stats.passes[0].vertices);
  EXPECT_EQ(pairwise_stats.crossings, direct_stats.crossings);
  EXPECT_EQ(direct.directions.size(), pairwise.directions.size());
  EXPECT_EQ(direct.triangles.size(), pairwise.triangles.size());
  EXPECT_TRUE(direct.triangles == pairwise.triangles);
  EXPECT_TRUE(direct.directions == pairwise.directions);
  EXPECT_EQ(direct.triangles.size(), 2 * direct.directions.size() - 4);
  for (size_t i = 0; i < maps.size(); ++i) {
    const MeshReport rep = analyze(TriMesh{direct.shapes[i], direct.triangles});
    EXPECT_TRUE(rep.closed() && rep.manifold() && rep.genus == 0 && rep.components == 1) << names[i];
  }
}

// N objects, n not a power of two: all share one connectivity and each reproduces its input.
TEST(Overlay, FiveObjectsShareOneExactConnectivity) {
  const std::vector<std::string> names = {"cube", "cylinder", "cone", "bowling_pin", "capsule"};
  const std::vector<TriMesh> meshes = test::built_in_shapes(names, 5);
  CompatOptions options;
  options.method = OverlayOptions{};
  options.measure = false;
  const auto [set, report] = make_compatible(meshes, names, options);
  ASSERT_EQ(set.num_objects(), 5);
  EXPECT_EQ(report.passes.size(), 1u);  // direct: all pairs at once
  for (int i = 0; i < 5; ++i) expect_reproduces(set.mesh(i), meshes[i], names[i]);
}

}  // namespace
}  // namespace mm

namespace mm {
namespace {

// Compatible simplification: reaches its target, keeps every shape valid and close, and the
// sphere map bijective.
// The size limit: refused from the maps' sizes alone when even the floor of the crossings exceeds
// it, else from the exact crossing count, before the supermesh is built.
TEST(Overlay, TheSupermeshSizeLimitIsCheckedBeforeItIsBuilt) {
  const TriMesh cube = make_shape("cube", {.resolution = 6});
  const TriMesh cylinder = make_shape("cylinder", {.resolution = 8});
  const std::vector<MappedShapes> maps = {mapped(cube), mapped(cylinder)};
  OverlayStats stats;
  const int vertices = static_cast<int>(overlay(maps, OverlaySchedule::direct, &stats).directions.size());
  const double floor = supermesh_vertices_floor({cube.num_vertices(), cylinder.num_vertices()});
  ASSERT_LT(floor, vertices);  // a floor indeed
  auto message = [&](double limit) {
    try {
      (void)overlay(maps, OverlaySchedule::direct, nullptr, limit);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(floor - 1).find("at least about"), std::string::npos) << message(floor - 1);
  const std::string exact = message(vertices - 1);
  EXPECT_EQ(exact.find("at least"), std::string::npos) << exact;
  EXPECT_NE(exact.find("more than the limit of"), std::string::npos) << exact;
  EXPECT_EQ(message(vertices), "no error");
  EXPECT_THROW(require_supermesh_within({3000000, 3000000, 3000000}, kMaxSupermeshVertices), InvalidInput);
  EXPECT_NO_THROW(require_supermesh_within({100000, 100000}, kMaxSupermeshVertices));
}

TEST(SimplifyCompatible, ReducesASupermeshKeepingEveryShapeValid) {
  const TriMesh capsule = make_shape("capsule", {.resolution = 12});
  const TriMesh pin = make_shape("bowling_pin", {.resolution = 12});
  MappedShapes s = overlay(mapped(capsule), mapped(pin));
  CompatibleSet set{{"capsule", "pin"}, s.triangles, s.shapes};
  const int before = set.num_vertices();
  SimplifyReport report;
  simplify_compatible(set, s.directions, {.target_vertices = before / 4, .max_error = INFINITY}, &report);
  EXPECT_EQ(report.vertices_before, before);
  EXPECT_LE(set.num_vertices(), before / 4 + 1);
  EXPECT_GT(report.worst_error, 0);
  ASSERT_EQ(s.directions.size(), static_cast<size_t>(set.num_vertices()));
  for (const Tri& t : set.triangles) EXPECT_GT(s.directions[t[0]].dot(s.directions[t[1]].cross(s.directions[t[2]])), 0);
  const std::vector<const TriMesh*> inputs = {&capsule, &pin};
  for (int i = 0; i < 2; ++i) {
    const TriMesh out = set.mesh(i);
    const MeshReport r = analyze(out);
    EXPECT_TRUE(r.morphable()) << i;
    EXPECT_EQ(r.degenerate_faces, 0) << i;
    EXPECT_LT(surface_distance(out, *inputs[i]).hausdorff(), 0.02 * bounding_box(*inputs[i]).diagonal()) << i;
  }
}

// The default (exact) clean-up changes no shape: flat regions shared by all shapes go, the
// surfaces stay the same to rounding.
TEST(SimplifyCompatible, ExactCleanUpChangesNoShape) {
  const TriMesh cube = make_shape("cube", {.resolution = 8});
  const TriMesh prism = make_shape("prism", {.resolution = 8});
  MappedShapes s = overlay(mapped(cube), mapped(prism));
  CompatibleSet set{{"cube", "prism"}, s.triangles, s.shapes};
  SimplifyReport report;
  simplify_compatible(set, s.directions, {}, &report);
  EXPECT_LT(report.vertices_after, report.vertices_before);  // both are flat-faced: much goes
  EXPECT_LE(report.worst_error, 1e-12);
  expect_reproduces(set.mesh(0), cube, "cube");
  expect_reproduces(set.mesh(1), prism, "prism");
}

}  // namespace
}  // namespace mm
