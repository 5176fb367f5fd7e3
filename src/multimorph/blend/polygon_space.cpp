// Generalized barycentric coordinates in a convex polygon, and the 2D morphing space.
#include "multimorph/blend/polygon_space.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "multimorph/blend/detail/space_common.h"
#include "multimorph/core/errors.h"

namespace mm {
namespace detail {

double diameter(std::span<const Vec2> polygon) {
  Vec2 lo = polygon[0], hi = polygon[0];
  for (const Vec2& q : polygon) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).norm();
}

//! \throw InvalidInput unless strictly convex and counter-clockwise. Returns the diameter.
double check_polygon(std::span<const Vec2> polygon) {
  const size_t n = polygon.size();
  if (n < 3) throw InvalidInput("a polygon needs at least 3 vertices, got " + std::to_string(n));
  for (const Vec2& q : polygon)
    if (!q.allFinite()) throw InvalidInput("polygon vertex is not finite");
  const double d = diameter(polygon);
  if (!(d > 0.0)) throw InvalidInput("polygon is degenerate (all vertices coincide)");
  double turning = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e0 = polygon[(i + 1) % n] - polygon[i];
    const Vec2 e1 = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    const double c = cross2(e0, e1);
    if (!(c > 1e-12 * d * d))
      throw InvalidInput("polygon is not strictly convex and counter-clockwise at vertex " +
                         std::to_string((i + 1) % n));
    turning += std::atan2(c, e0.dot(e1));
  }
  if (std::abs(turning - 2 * std::numbers::pi) > 1e-6) throw InvalidInput("polygon winds more than once (not simple)");
  return d;
}

Vec2 closest_on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 e = b - a;
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return t == 0.0 ? a : t == 1.0 ? b : Vec2(a + t * e);  // the vertices exactly
}

// cos/sin of multiples of 90° are not exactly 0 in double; the spaces' vertices should be.

// Signed distances of p to the edge lines (positive inside).
std::vector<double> edge_distances(std::span<const Vec2> polygon, const Vec2& p) {
  const size_t n = polygon.size();
  std::vector<double> dist(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e = polygon[(i + 1) % n] - polygon[i];
    dist[i] = cross2(e, p - polygon[i]) / e.norm();
  }
  return dist;
}

// The coordinates; `d` is the polygon's diameter (tolerances scale with it).
std::vector<double> coordinates_2d(std::span<const Vec2> q, const Vec2& p, PolygonCoordinates kind, double d) {
  if (!p.allFinite()) throw InvalidInput("point is not finite");
  const size_t n = q.size();
  const double tol = kBoundaryTolerance * d;
  const std::vector<double> dist = edge_distances(q, p);
  for (size_t i = 0; i < n; ++i)
    if (dist[i] < -tol)
      throw InvalidInput("point " + point_text(p) + " is outside the polygon (beyond the edge from vertex " +
                         std::to_string(i) + " to " + std::to_string((i + 1) % n) + ")");
  std::vector<double> lambda(n, 0.0);
  for (size_t i = 0; i < n; ++i)
    if ((p - q[i]).norm() <= tol) {
      lambda[i] = 1.0;
      return lambda;
    }
  for (size_t i = 0; i < n; ++i)
    if (dist[i] <= tol) {  // on edge i: the coordinates are linear there (every kind's limit)
      const size_t j = (i + 1) % n;
      const Vec2 e = q[j] - q[i];
      const double t = std::clamp((p - q[i]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      lambda[i] = 1.0 - t;
      lambda[j] = t;
      return lambda;
    }
  // Strictly inside: every A_i > 0 (at least tol·|e|/2), so the divisions below are safe.
  std::vector<double> A(n), r(n);
  for (size_t i = 0; i < n; ++i) {
    A[i] = 0.5 * cross2(q[i] - p, q[(i + 1) % n] - p);
    r[i] = (q[i] - p).norm();
  }
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const size_t im = (i + n - 1) % n, ip = (i + 1) % n;
    double numerator = 0.0;
    switch (kind) {
      case PolygonCoordinates::wachspress:  // eq. 3.3: A(q_{i-1}, q_i, q_{i+1})
        numerator = 0.5 * cross2(q[i] - q[im], q[ip] - q[im]);
        break;
      case PolygonCoordinates::mean_value: {
        const double B = 0.5 * cross2(q[im] - p, q[ip] - p);
        numerator = r[ip] * A[im] - r[i] * B + r[im] * A[i];
        break;
      }
      case PolygonCoordinates::discrete_harmonic: {
        const double B = 0.5 * cross2(q[im] - p, q[ip] - p);
        numerator = r[ip] * r[ip] * A[im] - r[i] * r[i] * B + r[im] * r[im] * A[i];
        break;
      }
    }
    lambda[i] = numerator / (A[im] * A[i]);  // eq. 3.3
    sum += lambda[i];
  }
  for (double& x : lambda) x /= sum;  // eq. 3.4
  if (kind != PolygonCoordinates::discrete_harmonic) tidy(lambda);
  return lambda;
}
}  // namespace detail

using namespace detail;

std::string to_string(PolygonCoordinates kind) {
  switch (kind) {
    case PolygonCoordinates::wachspress:
      return "wachspress";
    case PolygonCoordinates::mean_value:
      return "mean-value";
    case PolygonCoordinates::discrete_harmonic:
      return "discrete-harmonic";
  }
  return "?";
}

PolygonCoordinates parse_polygon_coordinates(std::string_view name) {
  for (auto k : {PolygonCoordinates::wachspress, PolygonCoordinates::mean_value, PolygonCoordinates::discrete_harmonic})
    if (name == to_string(k)) return k;
  throw InvalidInput("unknown coordinates '" + std::string(name) + "' (wachspress, mean-value, discrete-harmonic)");
}

std::vector<Vec2> morphing_polygon(int n) {
  if (n < 3) throw InvalidInput("a morphing polygon needs at least 3 objects, got " + std::to_string(n));
  std::vector<Vec2> q(n);
  for (int i = 0; i < n; ++i) {
    const double a = std::numbers::pi / 2 + 2 * std::numbers::pi * i / n;
    q[i] = {snap(std::cos(a)), snap(std::sin(a))};
  }
  return q;
}

std::vector<double> polygon_coordinates(std::span<const Vec2> polygon, const Vec2& p, PolygonCoordinates kind) {
  const double d = check_polygon(polygon);
  return coordinates_2d(polygon, p, kind, d);
}
std::vector<double> wachspress_coordinates(std::span<const Vec2> polygon, const Vec2& p) {
  return polygon_coordinates(polygon, p, PolygonCoordinates::wachspress);
}
std::vector<double> mean_value_coordinates(std::span<const Vec2> polygon, const Vec2& p) {
  return polygon_coordinates(polygon, p, PolygonCoordinates::mean_value);
}
std::vector<double> discrete_harmonic_coordinates(std::span<const Vec2> polygon, const Vec2& p) {
  return polygon_coordinates(polygon, p, PolygonCoordinates::discrete_harmonic);
}

Vec2 closest_point_in_polygon(std::span<const Vec2> polygon, const Vec2& p) {
  check_polygon(polygon);
  const std::vector<double> dist = edge_distances(polygon, p);
  if (*std::min_element(dist.begin(), dist.end()) >= 0.0) return p;
  Vec2 best = polygon[0];
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 c = closest_on_segment(polygon[i], polygon[(i + 1) % polygon.size()], p);
    if ((c - p).squaredNorm() < best_d) {
      best_d = (c - p).squaredNorm();
      best = c;
    }
  }
  return best;
}

SpaceWeights<Vec2> polygon_weights(int n, const Vec2& p, const MorphingSpaceOptions& options) {
  if (n < 2) throw InvalidInput("a morphing space needs at least 2 objects, got " + std::to_string(n));
  if (!p.allFinite()) throw InvalidInput("point is not finite");
  SpaceWeights<Vec2> r;
  r.point = p;
  if (n == 2) {  // the segment q0 = (0, 1), q1 = (0, -1)
    const double tol = kBoundaryTolerance * 2.0;
    const bool inside = std::abs(p.x()) <= tol && std::abs(p.y()) <= 1.0 + tol;
    if (!inside) {
      if (!options.clamp)
        throw InvalidInput("point " + point_text(p) +
                           " is outside the morphing space (for 2 objects: the segment from (0, 1) to (0, -1))");
      r.point = {0.0, std::clamp(p.y(), -1.0, 1.0)};
      r.clamped = true;
    }
    const double y = std::clamp(r.point.y(), -1.0, 1.0);
    r.weights = {0.5 * (1.0 + y), 0.5 * (1.0 - y)};
    return r;
  }
  const std::vector<Vec2> q = morphing_polygon(n);
  const double d = diameter(q);
  const std::vector<double> dist = edge_distances(q, p);
  if (*std::min_element(dist.begin(), dist.end()) < -kBoundaryTolerance * d) {
    if (!options.clamp)
      throw InvalidInput("point " + point_text(p) + " is outside the morphing polygon of " + std::to_string(n) +
                         " objects (vertices at angle 90° + 360°·i/" + std::to_string(n) + " on the unit circle)");
    r.point = closest_point_in_polygon(q, p);
    r.clamped = true;
  }
  r.weights = coordinates_2d(q, r.point, options.coordinates, d);
  return r;
}
}  // namespace mm
