// Coordinates in a tetrahedron and a convex polyhedron, and the 3D morphing spaces.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "coordinate_checks.h"
#include "multimorph/blend/polyhedron_space.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

using namespace mm::test;

TEST(MorphingPolyhedron, RegularSolidsOnTheUnitSphere) {
  const std::map<int, int> faces = {{4, 4}, {6, 8}, {8, 6}, {12, 20}, {20, 12}};
  for (const auto& [n, f] : faces) {
    const ConvexPolyhedron P = morphing_polyhedron(n);
    ASSERT_EQ(static_cast<int>(P.vertices.size()), n);
    EXPECT_EQ(static_cast<int>(P.faces.size()), f) << n;
    int corners = 0;
    for (const auto& face : P.faces) corners += static_cast<int>(face.size());
    EXPECT_EQ(n - corners / 2 + f, 2) << "Euler characteristic, n = " << n;
    for (const Vec3& v : P.vertices) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
    for (size_t i = 1; i < P.vertices.size(); ++i)
      EXPECT_LE(P.vertices[i].z(), P.vertices[i - 1].z() + 1e-9);  // top down
    // Faces counter-clockwise from outside: Newell normal points away from the centre.
    for (const auto& face : P.faces) {
      Vec3 nrm = Vec3::Zero(), c = Vec3::Zero();
      for (size_t k = 0; k < face.size(); ++k) {
        nrm += P.vertices[face[k]].cross(P.vertices[face[(k + 1) % face.size()]]);
        c += P.vertices[face[k]];
      }
      EXPECT_GT(nrm.dot(c), 0.0);
    }
  }
  const ConvexPolyhedron T = morphing_polyhedron(4);
  EXPECT_NEAR((T.vertices[0] - Vec3(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(T.vertices[1].x(), 0.0, 1e-15);  // object 1 at 90°
  EXPECT_GT(T.vertices[1].y(), 0.0);
  EXPECT_THROW((void)morphing_polyhedron(5), InvalidInput);
}

TEST(PolyhedronCoordinates, PropertiesInsideAtVerticesAndOnFaces) {
  std::mt19937 rng(5);
  for (int n : {4, 6, 8, 12, 20}) {
    const ConvexPolyhedron P = morphing_polyhedron(n);
    for (auto kind : {PolyhedronCoordinates::wachspress, PolyhedronCoordinates::mean_value}) {
      if (kind == PolyhedronCoordinates::mean_value && (n == 8 || n == 20)) {  // square / pentagon faces
        EXPECT_THROW((void)polyhedron_coordinates(P, Vec3::Zero(), kind), InvalidInput);
        continue;
      }
      for (int k = 0; k < 100; ++k) {
        const Vec3 p = random_inside(P.vertices, rng);
        expect_coordinates(polyhedron_coordinates(P, p, kind), P.vertices, p);
      }
      for (int v = 0; v < n; ++v) {
        const auto l = polyhedron_coordinates(P, P.vertices[v], kind);
        for (int j = 0; j < n; ++j) EXPECT_EQ(l[j], v == j ? 1.0 : 0.0);
      }
      for (const auto& face : P.faces) {
        Vec3 c = Vec3::Zero();
        for (int v : face) c += P.vertices[v];
        c /= static_cast<double>(face.size());
        const Vec3 on = 0.7 * c + 0.3 * P.vertices[face[0]];
        const auto l = polyhedron_coordinates(P, on, kind);
        expect_coordinates(l, P.vertices, on);
        for (int v = 0; v < n; ++v)
          if (std::find(face.begin(), face.end(), v) == face.end()) EXPECT_EQ(l[v], 0.0);
        // just inside the face: continuous with the face's value
        const Vec3 in = on - 1e-9 * c.normalized();
        const auto li = polyhedron_coordinates(P, in, kind);
        expect_coordinates(li, P.vertices, in);
        for (int v = 0; v < n; ++v) EXPECT_NEAR(li[v], l[v], 1e-6);
      }
    }
  }
}

TEST(PolyhedronCoordinates, TetrahedronIsUniqueBarycentric) {
  const ConvexPolyhedron T = morphing_polyhedron(4);
  const std::array<Vec3, 4> t = {T.vertices[0], T.vertices[1], T.vertices[2], T.vertices[3]};
  std::mt19937 rng(9);
  for (int k = 0; k < 50; ++k) {
    const Vec3 p = random_inside(T.vertices, rng);
    const auto bary = tetrahedron_coordinates(t, p);
    for (auto kind : {PolyhedronCoordinates::wachspress, PolyhedronCoordinates::mean_value}) {
      const auto l = polyhedron_coordinates(T, p, kind);
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(l[i], bary[i], kEps);
    }
    const auto w = polyhedron_weights(4, p);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w.weights[i], bary[i], kEps);
  }
  // A horizontal slice at the apex's height is the apex alone; at the bottom, the triangle.
  EXPECT_NEAR(polyhedron_weights(4, {0, 0, 1}).weights[0], 1.0, kEps);
  EXPECT_NEAR(polyhedron_weights(4, {0, 0, -1.0 / 3}).weights[0], 0.0, kEps);
}

TEST(PolyhedronWeights, OutsideThrowsUnlessClamped) {
  EXPECT_THROW((void)polyhedron_weights(6, {0, 0, 1.5}), InvalidInput);
  EXPECT_THROW((void)polyhedron_weights(4, {0, 0, -0.5}), InvalidInput);
  const auto r = polyhedron_weights(6, {0, 0, 1.5}, {.clamp = true});
  EXPECT_TRUE(r.clamped);
  EXPECT_NEAR((r.point - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.weights[0], 1.0, 1e-12);
  const auto s =
      polyhedron_weights(12, {2, 0.1, 0.05}, {.coordinates = PolyhedronCoordinates::mean_value, .clamp = true});
  EXPECT_TRUE(s.clamped);
  expect_coordinates(s.weights, morphing_polyhedron(12).vertices, s.point);
  const auto c = polyhedron_weights(8, {2, 0.1, 0.05}, {.clamp = true});
  EXPECT_TRUE(c.clamped);
  expect_coordinates(c.weights, morphing_polyhedron(8).vertices, c.point);
}

TEST(ConvexPolyhedron, RejectsPointsThatAreNotCorners) {
  std::vector<Vec3> pts = morphing_polyhedron(6).vertices;
  pts.push_back({0, 0, 0});  // inside
  EXPECT_THROW((void)convex_polyhedron(pts), InvalidInput);
  EXPECT_THROW((void)convex_polyhedron({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), InvalidInput);  // coplanar
}

// ---- independent and data-driven weights -------------------------------------------------------

}  // namespace
}  // namespace mm
