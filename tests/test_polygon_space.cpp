// Coordinates in a convex polygon (against CGAL's Barycentric_coordinates_2) and the 2D morphing space.
#include <CGAL/Barycentric_coordinates_2/Discrete_harmonic_coordinates_2.h>
#include <CGAL/Barycentric_coordinates_2/Mean_value_coordinates_2.h>
#include <CGAL/Barycentric_coordinates_2/Wachspress_coordinates_2.h>
#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "coordinate_checks.h"
#include "multimorph/blend/polygon_space.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace {

using namespace mm::test;

const PolygonCoordinates kKinds[] = {PolygonCoordinates::wachspress, PolygonCoordinates::mean_value,
                                     PolygonCoordinates::discrete_harmonic};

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
  auto A = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  };
  const double area = A(t[0], t[1], t[2]);
  const std::vector<double> expected = {A(p, t[1], t[2]) / area, A(t[0], p, t[2]) / area,
                                        A(t[0], t[1], p) / area};  // eq. 3.2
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

}  // namespace
}  // namespace mm
