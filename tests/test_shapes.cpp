// Tests for shapes/shapes.h: every built-in shape is a valid morphing input (closed, manifold,
// genus 0, outward, no slivers, no self-intersection), and the simple ones match their formulas.
#include "multimorph/shapes/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <tuple>

#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"

namespace mm {
namespace {

double min_angle_degrees(const TriMesh& mesh) {
  double best = 180.0;
  for (const Tri& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = mesh.positions[t[k]];
      const Vec3 e1 = (mesh.positions[t[(k + 1) % 3]] - a).normalized();
      const Vec3 e2 = (mesh.positions[t[(k + 2) % 3]] - a).normalized();
      best = std::min(best, std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * 180.0 / std::numbers::pi);
    }
  return best;
}

// Sign of the volume of tetrahedron (a, b, c, d), 0 when within a relative tolerance of flat.
int orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a;
  const Vec3 v = c - a;
  const Vec3 w = d - a;
  const double det = u.dot(v.cross(w));
  const double scale = u.norm() * v.norm() * w.norm();
  if (std::abs(det) <= 1e-10 * scale) return 0;
  return det > 0 ? 1 : -1;
}

// Segment pq crosses the interior of triangle abc (strictly: touching does not count).
bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int sp = orient(a, b, c, p);
  const int sq = orient(a, b, c, q);
  if (sp == 0 || sq == 0 || sp == sq) return false;
  const int s1 = orient(p, q, a, b);
  const int s2 = orient(p, q, b, c);
  const int s3 = orient(p, q, c, a);
  return s1 != 0 && s1 == s2 && s2 == s3;
}

// Counts pairs of triangles that cross: an edge of one (not through a shared vertex) passes
// through the other. Sweep over boxes sorted by x.
int crossing_pairs(const TriMesh& mesh) {
  const int nf = mesh.num_faces();
  std::vector<Vec3> lo(nf);
  std::vector<Vec3> hi(nf);
  std::vector<int> order(nf);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    lo[f] = mesh.positions[t[0]].cwiseMin(mesh.positions[t[1]]).cwiseMin(mesh.positions[t[2]]);
    hi[f] = mesh.positions[t[0]].cwiseMax(mesh.positions[t[1]]).cwiseMax(mesh.positions[t[2]]);
    order[f] = f;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lo[a].x() < lo[b].x(); });
  const auto crosses = [&](const Tri& s, const Tri& t) {  // an edge of s avoiding t's vertices pierces t
    const auto& p = mesh.positions;
    for (int k = 0; k < 3; ++k) {
      const int a = s[k];
      const int b = s[(k + 1) % 3];
      if (std::find(t.begin(), t.end(), a) != t.end() || std::find(t.begin(), t.end(), b) != t.end()) continue;
      if (segment_crosses(p[a], p[b], p[t[0]], p[t[1]], p[t[2]])) return true;
    }
    return false;
  };
  int count = 0;
  for (int i = 0; i < nf; ++i) {
    const int f = order[i];
    for (int j = i + 1; j < nf && lo[order[j]].x() <= hi[f].x(); ++j) {
      const int g = order[j];
      if ((lo[g].array() > hi[f].array()).any() || (lo[f].array() > hi[g].array()).any()) continue;
      const Tri& s = mesh.triangles[f];
      const Tri& t = mesh.triangles[g];
      int shared = 0;
      for (int v : s) shared += std::count(t.begin(), t.end(), v);
      if (shared >= 2) continue;  // neighbours across an edge: see the fold test
      if (crosses(s, t) || crosses(t, s)) ++count;
    }
  }
  return count;
}

// Largest angle between the normals of two triangles sharing an edge (180: folded flat).
double max_dihedral_turn_degrees(const TriMesh& mesh) {
  std::map<std::pair<int, int>, Vec3> normal_of_edge;
  double worst = 0.0;
  for (const Tri& t : mesh.triangles) {
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]).normalized();
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      const auto it = normal_of_edge.find({b, a});
      if (it != normal_of_edge.end()) {
        worst = std::max(worst, std::acos(std::clamp(n.dot(it->second), -1.0, 1.0)) * 180.0 / std::numbers::pi);
      } else {
        normal_of_edge[{a, b}] = n;
      }
    }
  }
  return worst;
}

using ShapeCase = std::tuple<std::string, int>;

class ShapeProperties : public testing::TestWithParam<ShapeCase> {};

TEST_P(ShapeProperties, IsAValidMorphingInput) {
  const auto& [name, resolution] = GetParam();
  const TriMesh mesh = make_shape(name, {.resolution = resolution});
  const MeshReport r = analyze(mesh);
  EXPECT_TRUE(r.closed()) << r.boundary_edges << " boundary edges";
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(r.genus, name == "torus" ? 1 : 0);
  EXPECT_GT(r.volume, 0.0) << "faces point inward";
  EXPECT_EQ(r.invalid_faces, 0);
  EXPECT_EQ(r.nonfinite_vertices, 0);
  EXPECT_EQ(r.degenerate_faces, 0);
  EXPECT_EQ(r.duplicate_faces, 0);
  EXPECT_EQ(r.unused_vertices, 0);
  EXPECT_EQ(r.morphable(), name != "torus");
}

TEST_P(ShapeProperties, HasNoSelfIntersectionOrFold) {
  const auto& [name, resolution] = GetParam();
  const TriMesh mesh = make_shape(name, {.resolution = resolution});
  EXPECT_EQ(crossing_pairs(mesh), 0);
  EXPECT_LT(max_dihedral_turn_degrees(mesh), 150.0);  // 180 would be a fold; prism edges turn 120
}

TEST_P(ShapeProperties, IsCentredAndAboutUnitSize) {
  const auto& [name, resolution] = GetParam();
  const BoundingBox box = bounding_box(make_shape(name, {.resolution = resolution}));
  EXPECT_LT(box.center().norm(), 1e-12);
  const double largest = (box.max - box.min).maxCoeff();
  EXPECT_GT(largest, 0.8);
  EXPECT_LT(largest, 1.25);
}

// Smallest triangle angle, measured (degrees) at resolution 8 / 40:
//   sphere 54 / 54, cube 45 / 45, cylinder 34 / 34, cone 34 / 34, capsule 37 / 42,
//   bowling_pin 30 / 35, hose 41 / 39, wine_glass 9.2 / 34 (its 0.02-thick foot edge against
//   0.125-long edges), mushroom 28 / 36, prism 43 / 45, decahedron 60 / 60, letter_g 26 / 36,
//   hammer 16 / 41 (a 0.045 slab of the grid at resolution 8), two_cylinder 33 / 34, torus 30 / 29.
TEST_P(ShapeProperties, HasNoSliverTriangles) {
  const auto& [name, resolution] = GetParam();
  const double angle = min_angle_degrees(make_shape(name, {.resolution = resolution}));
  double bound = 20.0;
  if (resolution < 16 && (name == "wine_glass" || name == "hammer")) bound = 8.0;
  EXPECT_GT(angle, bound);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapeProperties, testing::Combine(testing::ValuesIn(shape_names()), testing::Values(8, 40)),
                         [](const testing::TestParamInfo<ShapeCase>& info) {
                           return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param));
                         });

TEST(Shapes, NamesAreFixedWithTorusLast) {
  const auto& names = shape_names();
  ASSERT_EQ(names.size(), 15u);
  EXPECT_EQ(names.front(), "sphere");
  EXPECT_EQ(names.back(), "torus");
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
}

TEST(Shapes, VertexCountGrowsWithResolution) {
  for (const std::string& name : shape_names()) {
    int previous = 0;
    for (int resolution : {3, 8, 16, 40, 64}) {
      if (resolution < shape_min_resolution(name)) continue;
      const int n = make_shape(name, {.resolution = resolution}).num_vertices();
      EXPECT_GT(n, previous) << name << " at resolution " << resolution;
      previous = n;
    }
  }
}

TEST(Shapes, AreValidAndDisjointAtTheirMinimumResolution) {
  for (const std::string& name : shape_names()) {
    const int lo = shape_min_resolution(name);
    EXPECT_GE(lo, 3);
    for (int resolution : {lo, lo + 1, lo + 2}) {
      const TriMesh mesh = make_shape(name, {.resolution = resolution});
      const MeshReport r = analyze(mesh);
      EXPECT_TRUE(r.closed() && r.manifold() && r.consistently_oriented) << name << " " << resolution;
      EXPECT_EQ(r.genus, name == "torus" ? 1 : 0) << name << " " << resolution;
      EXPECT_GT(r.volume, 0.0) << name << " " << resolution;
      EXPECT_EQ(r.degenerate_faces, 0) << name << " " << resolution;
      EXPECT_EQ(crossing_pairs(mesh), 0) << name << " " << resolution;
    }
  }
}

TEST(Shapes, AreDeterministic) {
  const TriMesh a = make_shape("wine_glass", {.resolution = 20});
  const TriMesh b = make_shape("wine_glass", {.resolution = 20});
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(Shapes, SphereMatchesItsFormulas) {
  const MeshReport r = analyze(make_shape("sphere", {.resolution = 64}));
  const double pi = std::numbers::pi;
  EXPECT_NEAR(r.volume, pi / 6.0, 0.01 * pi / 6.0);  // radius 1/2
  EXPECT_NEAR(r.area, pi, 0.01 * pi);
  const TriMesh mesh = make_shape("sphere", {.resolution = 16});
  for (const Vec3& p : mesh.positions) EXPECT_NEAR(p.norm(), 0.5, 1e-12);
}

TEST(Shapes, CubeMatchesItsFormulasAndHasSixFaceDirections) {
  const TriMesh mesh = make_shape("cube", {.resolution = 7});
  const MeshReport r = analyze(mesh);
  EXPECT_NEAR(r.volume, 1.0, 1e-12);
  EXPECT_NEAR(r.area, 6.0, 1e-12);
  EXPECT_EQ(mesh.num_faces(), 6 * 7 * 7 * 2);  // a 7 x 7 grid per face
  std::set<std::array<long, 3>> directions;
  for (const Tri& t : mesh.triangles) {
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]).normalized();
    directions.insert({std::lround(n.x() * 1e6), std::lround(n.y() * 1e6), std::lround(n.z() * 1e6)});
  }
  EXPECT_EQ(directions.size(), 6u);
}

TEST(Shapes, CylinderMatchesItsFormulas) {
  const MeshReport r = analyze(make_shape("cylinder", {.resolution = 64}));
  const double pi = std::numbers::pi;
  EXPECT_NEAR(r.volume, pi / 4.0, 0.01 * pi / 4.0);  // radius 1/2, height 1
  EXPECT_NEAR(r.area, 1.5 * pi, 0.01 * 1.5 * pi);
}

TEST(Shapes, HoseIsLongAndThin) {
  for (int resolution : {8, 40}) {
    const MeshReport r = analyze(make_shape("hose", {.resolution = resolution}));
    // A tube of radius a and length L has area 2 pi a L and volume pi a^2 L: width 4V/A.
    const double width = 4.0 * r.volume / r.area;
    const double length = r.area / (std::numbers::pi * width);
    EXPECT_GE(length / width, 10.0) << "resolution " << resolution;
  }
}

TEST(Shapes, RejectUnknownNamesAndBadResolutions) {
  EXPECT_THROW((void)make_shape("dodecahedron"), InvalidInput);
  try {
    (void)make_shape("teapot");
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("wine_glass"), std::string::npos) << "the message lists the names";
  }
  EXPECT_THROW((void)make_shape("sphere", {.resolution = 2}), InvalidInput);
  EXPECT_THROW((void)make_shape("cube", {.resolution = -5}), InvalidInput);
  EXPECT_THROW((void)make_shape("cube", {.resolution = 100000}), InvalidInput);
  EXPECT_THROW((void)make_shape("wine_glass", {.resolution = shape_min_resolution("wine_glass") - 1}), InvalidInput);
  EXPECT_THROW((void)shape_min_resolution("teapot"), InvalidInput);
}

}  // namespace
}  // namespace mm
