// Weight definition: generalized barycentric coordinates and the morphing spaces (blend/weights.h).
#include "multimorph/blend/weights.h"

#include <CGAL/Barycentric_coordinates_2/Discrete_harmonic_coordinates_2.h>
#include <CGAL/Barycentric_coordinates_2/Mean_value_coordinates_2.h>
#include <CGAL/Barycentric_coordinates_2/Wachspress_coordinates_2.h>
#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

constexpr double kEps = 1e-12;
const PolygonCoordinates kKinds[] = {PolygonCoordinates::wachspress, PolygonCoordinates::mean_value,
                                     PolygonCoordinates::discrete_harmonic};

template <class P>
P combine(const std::vector<double>& l, const std::vector<P>& q) {
  P p = P::Zero();
  for (size_t i = 0; i < q.size(); ++i) p += l[i] * q[i];
  return p;
}

double sum(const std::vector<double>& l) {
  double s = 0;
  for (double x : l) s += x;
  return s;
}

// Checks Σλ = 1, Σλq = p, λ ≥ 0.
template <class P>
void expect_coordinates(const std::vector<double>& l, const std::vector<P>& q, const P& p, bool nonnegative = true) {
  ASSERT_EQ(l.size(), q.size());
  EXPECT_NEAR(sum(l), 1.0, kEps);
  EXPECT_LE((combine(l, q) - p).norm(), kEps) << "linear precision at " << p.transpose();
  if (nonnegative)
    for (double x : l) EXPECT_GE(x, 0.0);
}

// A random point strictly inside the convex hull of q.
template <class P>
P random_inside(const std::vector<P>& q, std::mt19937& rng) {
  std::exponential_distribution<double> e(1.0);
  std::vector<double> a(q.size());
  for (double& x : a) x = e(rng) + 1e-3;
  const double s = sum(a);
  for (double& x : a) x /= s;
  return combine(a, q);
}

TEST(MorphingPolygon, VerticesFollowTheDocumentedAngles) {
  const auto q = morphing_polygon(5);
  ASSERT_EQ(q.size(), 5u);
  EXPECT_NEAR(q[0].x(), 0.0, 1e-15);
  EXPECT_NEAR(q[0].y(), 1.0, 1e-15);
  for (int i = 0; i < 5; ++i) {
    const double a = std::numbers::pi / 2 + 2 * std::numbers::pi * i / 5;
    EXPECT_NEAR(q[i].x(), std::cos(a), 1e-15);
    EXPECT_NEAR(q[i].y(), std::sin(a), 1e-15);
  }
  // counter-clockwise: object 1 is to the left of object 0
  EXPECT_LT(q[1].x(), 0.0);
  EXPECT_THROW((void)morphing_polygon(2), InvalidInput);
}

TEST(PolygonCoordinates, PropertiesAtRandomPointsInside) {
  std::mt19937 rng(7);
  for (int n : {3, 4, 5, 6, 8, 12}) {
    const auto q = morphing_polygon(n);
    for (auto kind : kKinds)
      for (int k = 0; k < 200; ++k) {
        const Vec2 p = random_inside(q, rng);
        expect_coordinates(polygon_coordinates(q, p, kind), q, p);
      }
  }
}

TEST(PolygonCoordinates, ExactAtVerticesAndLinearOnEdges) {
  for (int n : {3, 5, 7}) {
    const auto q = morphing_polygon(n);
    for (auto kind : kKinds)
      for (int i = 0; i < n; ++i) {
        const auto at = polygon_coordinates(q, q[i], kind);
        for (int j = 0; j < n; ++j) EXPECT_EQ(at[j], i == j ? 1.0 : 0.0) << to_string(kind) << " vertex " << i;
        const int j = (i + 1) % n;
        for (double t : {1e-9, 0.25, 0.5, 0.9}) {
          const Vec2 p = (1 - t) * q[i] + t * q[j];
          const auto l = polygon_coordinates(q, p, kind);
          expect_coordinates(l, q, p);
          EXPECT_NEAR(l[i], 1 - t, kEps);
          EXPECT_NEAR(l[j], t, kEps);
        }
      }
  }
}

TEST(PolygonCoordinates, StableJustInsideAnEdgeAndNearAVertex) {
  const auto q = morphing_polygon(6);
  for (auto kind : kKinds)
    for (double d : {1e-3, 1e-7, 1e-10, 1e-11, 1e-13}) {
      const Vec2 mid = 0.5 * (q[0] + q[1]);
      const Vec2 p = mid - d * mid.normalized();  // toward the centre
      const auto l = polygon_coordinates(q, p, kind);
      expect_coordinates(l, q, p);
      const Vec2 v = (1 - d) * q[2];  // next to a vertex
      expect_coordinates(polygon_coordinates(q, v, kind), q, v);
    }
}

TEST(PolygonCoordinates, TriangleGivesBarycentricForEveryKind) {
  const std::vector<Vec2> t = {{0, 0}, {3, 0.5}, {1, 2}};
  const Vec2 p(1.2, 0.8);
  auto A = [](const Vec2& a, const Vec2& b, const Vec2& c) { return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()); };
  const double area = A(t[0], t[1], t[2]);
  const std::vector<double> expected = {A(p, t[1], t[2]) / area, A(t[0], p, t[2]) / area, A(t[0], t[1], p) / area};  // eq. 3.2
  for (auto kind : kKinds) {
    const auto l = polygon_coordinates(t, p, kind);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(l[i], expected[i], kEps) << to_string(kind);
  }
}

TEST(PolygonCoordinates, DiscreteHarmonicEqualsWachspressOnlyOnCyclicPolygons) {
  std::mt19937 rng(3);
  const auto q = morphing_polygon(7);  // inscribed in the unit circle
  for (int k = 0; k < 50; ++k) {
    const Vec2 p = random_inside(q, rng);
    const auto w = wachspress_coordinates(q, p), h = discrete_harmonic_coordinates(q, p);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(w[i], h[i], kEps);
  }
  const std::vector<Vec2> kite = {{0, -1}, {2, 0}, {0, 3}, {-2, 0}};  // not cyclic
  const auto w = wachspress_coordinates(kite, {0.3, 0.2}), h = discrete_harmonic_coordinates(kite, {0.3, 0.2});
  double diff = 0;
  for (int i = 0; i < 4; ++i) diff += std::abs(w[i] - h[i]);
  EXPECT_GT(diff, 1e-3);
}

TEST(PolygonCoordinates, AgreeWithCgal) {
  using K = CGAL::Simple_cartesian<double>;
  namespace BC = CGAL::Barycentric_coordinates;
  const std::vector<Vec2> q = {{0, 0}, {4, -0.5}, {6, 1.5}, {5.5, 4}, {2, 5}, {-1, 2.5}};  // irregular, convex
  std::vector<K::Point_2> cq;
  for (const Vec2& v : q) cq.emplace_back(v.x(), v.y());
  std::mt19937 rng(11);
  for (int k = 0; k < 100; ++k) {
    const Vec2 p = random_inside(q, rng);
    const K::Point_2 cp(p.x(), p.y());
    for (auto kind : kKinds) {
      std::vector<double> expected;
      if (kind == PolygonCoordinates::wachspress) BC::wachspress_coordinates_2(cq, cp, std::back_inserter(expected));
      if (kind == PolygonCoordinates::mean_value) BC::mean_value_coordinates_2(cq, cp, std::back_inserter(expected));
      if (kind == PolygonCoordinates::discrete_harmonic)
        BC::discrete_harmonic_coordinates_2(cq, cp, std::back_inserter(expected));
      const auto l = polygon_coordinates(q, p, kind);
      ASSERT_EQ(expected.size(), l.size());
      for (size_t i = 0; i < l.size(); ++i) EXPECT_NEAR(l[i], expected[i], 1e-12) << to_string(kind) << " " << i;
    }
  }
}

TEST(PolygonCoordinates, RejectsBadPolygonsAndOutsidePoints) {
  const auto q = morphing_polygon(5);
  EXPECT_THROW((void)wachspress_coordinates(q, {0, 1.01}), InvalidInput);
  EXPECT_THROW((void)wachspress_coordinates(q, {NAN, 0}), InvalidInput);
  const std::vector<Vec2> cw = {{0, 0}, {0, 1}, {1, 0}};
  EXPECT_THROW((void)wachspress_coordinates(cw, {0.2, 0.2}), InvalidInput);
  const std::vector<Vec2> dart = {{0, 0}, {2, 0}, {1, 0.2}, {1, 2}};
  EXPECT_THROW((void)mean_value_coordinates(dart, {1, 0.1}), InvalidInput);
  const std::vector<Vec2> collinear = {{0, 0}, {1, 0}, {2, 0}, {1, 1}};
  EXPECT_THROW((void)wachspress_coordinates(collinear, {1, 0.5}), InvalidInput);
}

TEST(PolygonWeights, ClampProjectsOutsidePointsToTheBoundary) {
  EXPECT_THROW((void)polygon_weights(4, {2, 2}), InvalidInput);
  const auto r = polygon_weights(4, {2, 2}, {.clamp = true});
  EXPECT_TRUE(r.clamped);
  // The square's edge from (0,1) to (-1,0)... the point (2,2) is nearest the edge q3=(1,0)–q0=(0,1) at (0.5, 0.5).
  EXPECT_NEAR(r.point.x(), 0.5, 1e-12);
  EXPECT_NEAR(r.point.y(), 0.5, 1e-12);
  EXPECT_NEAR(r.weights[0], 0.5, 1e-12);
  EXPECT_NEAR(r.weights[3], 0.5, 1e-12);
  const auto inside = polygon_weights(4, {0.1, 0.2}, {.clamp = true});
  EXPECT_FALSE(inside.clamped);
  EXPECT_EQ(inside.point, Vec2(0.1, 0.2));
}

TEST(PolygonWeights, TwoObjectsLiveOnASegment) {
  auto r = polygon_weights(2, {0, 1});
  EXPECT_EQ(r.weights, (std::vector<double>{1.0, 0.0}));
  r = polygon_weights(2, {0, -0.5});
  EXPECT_NEAR(r.weights[0], 0.25, 1e-15);
  EXPECT_NEAR(r.weights[1], 0.75, 1e-15);
  EXPECT_THROW((void)polygon_weights(2, {0.3, 0}), InvalidInput);
  EXPECT_THROW((void)polygon_weights(2, {0, 1.5}), InvalidInput);
  r = polygon_weights(2, {0.3, 1.5}, {.clamp = true});
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(r.weights, (std::vector<double>{1.0, 0.0}));
  EXPECT_THROW((void)polygon_weights(1, {0, 0}), InvalidInput);
}

TEST(PolygonWeights, CentreGivesEqualWeights) {
  for (auto kind : kKinds) {
    const auto r = polygon_weights(6, {0, 0}, {.coordinates = kind});
    for (double w : r.weights) EXPECT_NEAR(w, 1.0 / 6, kEps);
  }
}

// ---- 3D -----------------------------------------------------------------------------------------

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
    for (size_t i = 1; i < P.vertices.size(); ++i) EXPECT_LE(P.vertices[i].z(), P.vertices[i - 1].z() + 1e-9);  // top down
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
  const auto s = polyhedron_weights(12, {2, 0.1, 0.05}, {.coordinates = PolyhedronCoordinates::mean_value, .clamp = true});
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

TEST(ParseWeights, ByPositionAndByName) {
  const std::vector<std::string> names = {"cube", "G", "cylinder"};
  EXPECT_EQ(parse_weights("0.25, 0.25,0.5", names), (std::vector<double>{0.25, 0.25, 0.5}));
  EXPECT_EQ(parse_weights("cylinder=0.5,G=-0.25", names), (std::vector<double>{0.0, -0.25, 0.5}));
  EXPECT_EQ(parse_weights("1,2", names, 0), (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(parse_weights("1,2", names, 1), (std::vector<double>{1.0, 0.0, 2.0}));
  EXPECT_THROW((void)parse_weights("1,2", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("1,2,x", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("1,2,inf", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("cone=1", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("G=1,G=2", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("G=1,2", names), InvalidInput);
  EXPECT_THROW((void)parse_weights("", names), InvalidInput);
}

TEST(DataWeights, MinMaxNormalizedRecord) {
  const DataTable t = parse_csv("city,income,\"age, median\",flag\r\nPrague,30,40,x\nBrno,10,35,y\n\n\"Ostrava, CZ\",20,45,z\n", "t.csv");
  ASSERT_EQ(t.columns.size(), 4u);
  EXPECT_EQ(t.columns[2], "age, median");
  ASSERT_EQ(t.records.size(), 3u);
  EXPECT_EQ(t.records[2][0], "Ostrava, CZ");
  const auto w = record_weights(t, 2, {"-", "income", "age, median"});
  EXPECT_EQ(w, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(record_weights(t, 0, {"income"}, {.normalize = false}), (std::vector<double>{30.0}));
  EXPECT_THROW((void)record_weights(t, 0, {"flag"}), InvalidInput);    // not numbers
  EXPECT_THROW((void)record_weights(t, 0, {"height"}), InvalidInput);  // no such column
  EXPECT_THROW((void)record_weights(t, 3, {"income"}), InvalidInput);  // no such record
  const DataTable constant = parse_csv("a\n5\n5\n", "c.csv");
  EXPECT_EQ(record_weights(constant, 1, {"a"}), (std::vector<double>{0.0}));
  EXPECT_THROW((void)parse_csv("a,b\n1\n", "bad.csv"), IoError);
  EXPECT_THROW((void)parse_csv("a,b\n\"1,2\n", "bad.csv"), IoError);
  EXPECT_THROW((void)parse_csv("", "empty.csv"), IoError);
  EXPECT_THROW((void)read_csv("/nonexistent/table.csv"), IoError);
}

}  // namespace
}  // namespace mm
