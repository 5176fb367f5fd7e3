// Generalized barycentric coordinates in a convex polyhedron, and the 3D morphing spaces.
#include "multimorph/blend/polyhedron_space.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "multimorph/blend/detail/space_common.h"
#include "multimorph/core/errors.h"

namespace mm {

using namespace detail;

namespace {

struct Plane {
  Vec3 normal;                                                                         // outward unit
  double offset = 0.0;                                                                 // normal · x for x on the plane
  [[nodiscard]] double height(const Vec3& p) const { return offset - normal.dot(p); }  // ≥ 0 inside
};

double diameter(const std::vector<Vec3>& points) {
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& q : points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).norm();
}

// Newell's normal of a face (robust for any planar polygon), normalized.
Vec3 face_normal(const ConvexPolyhedron& P, const std::vector<int>& f) {
  Vec3 n = Vec3::Zero();
  for (size_t k = 0; k < f.size(); ++k) n += P.vertices[f[k]].cross(P.vertices[f[(k + 1) % f.size()]]);
  return n.normalized();
}

std::vector<Plane> face_planes(const ConvexPolyhedron& P) {
  std::vector<Plane> planes;
  for (const auto& f : P.faces) {
    Plane pl;
    pl.normal = face_normal(P, f);
    Vec3 c = Vec3::Zero();
    for (int v : f) c += P.vertices[v];
    pl.offset = pl.normal.dot(c / static_cast<double>(f.size()));
    planes.push_back(pl);
  }
  return planes;
}

// An orthonormal 2D frame of a plane, for the face polygons.
struct Frame {
  Vec3 origin, u, v;
  [[nodiscard]] Vec2 to2(const Vec3& x) const { return {(x - origin).dot(u), (x - origin).dot(v)}; }
};
Frame frame_of(const Vec3& origin, const Vec3& normal) {
  const Vec3 any = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = normal.cross(any).normalized();
  return {origin, u, normal.cross(u)};  // (u, v, normal) right-handed: CCW from outside stays CCW
}

// Closest point of the face polygon to p.
Vec3 closest_in_face(const ConvexPolyhedron& P, const std::vector<int>& f, const Plane& pl, const Vec3& p) {
  const Vec3 y = p + pl.height(p) * pl.normal;  // projection onto the plane
  bool inside = true;
  for (size_t k = 0; k < f.size() && inside; ++k) {
    const Vec3& a = P.vertices[f[k]];
    const Vec3& b = P.vertices[f[(k + 1) % f.size()]];
    inside = (b - a).cross(y - a).dot(pl.normal) >= 0.0;
  }
  if (inside) return y;
  Vec3 best = P.vertices[f[0]];
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < f.size(); ++k) {
    const Vec3& a = P.vertices[f[k]];
    const Vec3 e = P.vertices[f[(k + 1) % f.size()]] - a;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Vec3 c = t == 0.0 ? a : t == 1.0 ? Vec3(P.vertices[f[(k + 1) % f.size()]]) : Vec3(a + t * e);
    if ((c - p).squaredNorm() < best_d) {
      best_d = (c - p).squaredNorm();
      best = c;
    }
  }
  return best;
}

// For each vertex: its faces in counter-clockwise order seen from outside.
std::vector<std::vector<int>> vertex_faces(const ConvexPolyhedron& P, const std::vector<Plane>& planes) {
  std::vector<std::vector<int>> around(P.vertices.size());
  for (size_t f = 0; f < P.faces.size(); ++f)
    for (int v : P.faces[f]) around[v].push_back(static_cast<int>(f));
  for (auto& faces : around) {
    Vec3 axis = Vec3::Zero();
    for (int f : faces) axis += planes[f].normal;
    const Frame fr = frame_of(Vec3::Zero(), axis.normalized());
    std::sort(faces.begin(), faces.end(), [&](int a, int b) {
      const Vec2 pa = fr.to2(planes[a].normal), pb = fr.to2(planes[b].normal);
      return std::atan2(pa.y(), pa.x()) < std::atan2(pb.y(), pb.x());
    });
  }
  return around;
}

// Ju, Schaefer, Warren 2005, in the vector form: the mean vector m of each spherical triangle
// (1/2 Σ θ_e n_e over its arcs) written as Σ w_i u_i by Cramer's rule. Near a face, det → 0 for
// that face's triangle only, as a common factor of its three weights, so the normalized result
// stays accurate (the scalar half-angle form loses digits there). \pre triangular faces.
std::vector<double> mean_value_3d(const ConvexPolyhedron& P, const Vec3& x) {
  const size_t n = P.vertices.size();
  std::vector<double> d(n), w(n, 0.0);
  std::vector<Vec3> u(n);
  for (size_t v = 0; v < n; ++v) {
    d[v] = (P.vertices[v] - x).norm();
    u[v] = (P.vertices[v] - x) / d[v];
  }
  for (const auto& f : P.faces) {
    const std::array<int, 3> t = {f[0], f[1], f[2]};  // CCW from outside: det(u0, u1, u2) > 0
    Vec3 m = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const Vec3& a = u[t[i]];
      const Vec3& b = u[t[(i + 1) % 3]];
      const Vec3 c = a.cross(b);
      const double s = c.norm();
      m += 0.5 * std::atan2(s, a.dot(b)) * (c / s);  // arc length θ times the cone face's inward normal
    }
    const double det = u[t[0]].dot(u[t[1]].cross(u[t[2]]));
    for (int i = 0; i < 3; ++i) w[t[i]] += m.dot(u[t[(i + 1) % 3]].cross(u[t[(i + 2) % 3]])) / det / d[t[i]];
  }
  double sum = 0.0;
  for (double x_ : w) sum += x_;
  for (double& x_ : w) x_ /= sum;
  tidy(w);
  return w;
}

std::array<Vec3, 4> tetra(const ConvexPolyhedron& P) {
  return {P.vertices[0], P.vertices[1], P.vertices[2], P.vertices[3]};
}
}  // namespace

std::string to_string(PolyhedronCoordinates kind) {
  return kind == PolyhedronCoordinates::wachspress ? "wachspress" : "mean-value";
}

PolyhedronCoordinates parse_polyhedron_coordinates(std::string_view name) {
  if (name == "wachspress") return PolyhedronCoordinates::wachspress;
  if (name == "mean-value") return PolyhedronCoordinates::mean_value;
  throw InvalidInput("unknown 3D coordinates '" + std::string(name) + "' (wachspress, mean-value)");
}

ConvexPolyhedron convex_polyhedron(const std::vector<Vec3>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 4) throw InvalidInput("a polyhedron needs at least 4 vertices, got " + std::to_string(n));
  for (const Vec3& p : points)
    if (!p.allFinite()) throw InvalidInput("polyhedron vertex is not finite");
  const double d = diameter(points);
  const double tol = 1e-9 * d;
  std::set<std::vector<int>> seen;
  ConvexPolyhedron P;
  P.vertices = points;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Vec3 normal = (points[j] - points[i]).cross(points[k] - points[i]);
        if (normal.norm() <= 1e-9 * d * d) continue;  // collinear
        normal.normalize();
        int above = 0, below = 0;
        std::vector<int> on;
        for (int m = 0; m < n; ++m) {
          const double s = normal.dot(points[m] - points[i]);
          if (s > tol)
            ++above;
          else if (s < -tol)
            ++below;
          else
            on.push_back(m);
        }
        if (above > 0 && below > 0) continue;  // not a supporting plane
        if (above == 0 && below == 0) throw InvalidInput("polyhedron vertices are coplanar");
        if (above > 0) normal = -normal;  // outward: every other point below
        if (!seen.insert(on).second) continue;
        // Order the face's vertices counter-clockwise about the outward normal.
        Vec3 c = Vec3::Zero();
        for (int m : on) c += points[m];
        const Frame fr = frame_of(c / static_cast<double>(on.size()), normal);
        std::sort(on.begin(), on.end(), [&](int a, int b) {
          const Vec2 pa = fr.to2(points[a]), pb = fr.to2(points[b]);
          return std::atan2(pa.y(), pa.x()) < std::atan2(pb.y(), pb.x());
        });
        std::vector<Vec2> poly;
        for (int m : on) poly.push_back(fr.to2(points[m]));
        try {
          check_polygon(poly);
        } catch (const InvalidInput&) {
          throw InvalidInput("polyhedron vertex lies on an edge or inside a face of the hull (not a corner)");
        }
        P.faces.push_back(on);
      }
  std::vector<int> faces_at(n, 0);
  for (const auto& f : P.faces)
    for (int v : f) ++faces_at[v];
  for (int v = 0; v < n; ++v)
    if (faces_at[v] < 3)
      throw InvalidInput("polyhedron vertex " + std::to_string(v) + " is not a corner of the convex hull");
  return P;
}

ConvexPolyhedron morphing_polyhedron(int n) {
  std::vector<Vec3> q;
  auto ring = [&q](int count, double z, double start_deg) {
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    for (int i = 0; i < count; ++i) {
      const double a = (start_deg + 360.0 * i / count) * std::numbers::pi / 180.0;
      q.push_back({snap(r * std::cos(a)), snap(r * std::sin(a)), z});
    }
  };
  switch (n) {
    case 4:
      q.push_back({0, 0, 1});
      ring(3, -1.0 / 3.0, 90);
      break;
    case 6:
      q.push_back({0, 0, 1});
      ring(4, 0.0, 90);
      q.push_back({0, 0, -1});
      break;
    case 8:
      ring(4, 1 / std::sqrt(3.0), 90);
      ring(4, -1 / std::sqrt(3.0), 90);
      break;
    case 12:
      q.push_back({0, 0, 1});
      ring(5, 1 / std::sqrt(5.0), 90);
      ring(5, -1 / std::sqrt(5.0), 90 + 36);
      q.push_back({0, 0, -1});
      break;
    case 20: {  // the dual of the icosahedron: its face centres, projected to the sphere
      const ConvexPolyhedron ico = morphing_polyhedron(12);
      for (const auto& f : ico.faces) {
        Vec3 c = Vec3::Zero();
        for (int v : f) c += ico.vertices[v];
        q.push_back(c.normalized());
      }
      // Number as documented: top layer first, each layer CCW from +y.
      auto key = [](const Vec3& p) {
        double a = std::atan2(p.y(), p.x()) * 180.0 / std::numbers::pi - 90.0;
        while (a < -1e-9) a += 360.0;
        return std::pair<double, double>(-std::round(p.z() * 1e9) / 1e9, a);
      };
      std::sort(q.begin(), q.end(), [&](const Vec3& a, const Vec3& b) { return key(a) < key(b); });
      break;
    }
    default:
      throw InvalidInput("no regular polyhedron with " + std::to_string(n) +
                         " vertices for the 3D morphing space (4, 6, 8, 12 or 20 objects)");
  }
  return convex_polyhedron(q);
}

std::array<double, 4> tetrahedron_coordinates(const std::array<Vec3, 4>& t, const Vec3& p) {
  if (!p.allFinite()) throw InvalidInput("point is not finite");
  auto det = [](const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); };
  const double volume = det(t[1] - t[0], t[2] - t[0], t[3] - t[0]);
  const double d = diameter(std::vector<Vec3>(t.begin(), t.end()));
  if (!(std::abs(volume) > 1e-12 * d * d * d)) throw InvalidInput("tetrahedron is degenerate");
  std::array<double, 4> lambda;
  for (int i = 0; i < 4; ++i) {
    std::array<Vec3, 4> s = t;
    s[i] = p;
    lambda[i] = det(s[1] - s[0], s[2] - s[0], s[3] - s[0]) / volume;
  }
  const double tol = kBoundaryTolerance;
  for (int i = 0; i < 4; ++i)
    if (lambda[i] < -tol) throw InvalidInput("point " + point_text(p) + " is outside the tetrahedron");
  std::vector<double> w(lambda.begin(), lambda.end());
  for (double& x : w) x = std::max(x, 0.0);
  tidy(w);
  std::copy(w.begin(), w.end(), lambda.begin());
  return lambda;
}

std::vector<double> polyhedron_coordinates(const ConvexPolyhedron& P, const Vec3& p, PolyhedronCoordinates kind) {
  if (!p.allFinite()) throw InvalidInput("point is not finite");
  if (kind == PolyhedronCoordinates::mean_value)
    for (const auto& f : P.faces)
      if (f.size() != 3)
        throw InvalidInput(
            "3D mean value coordinates need triangular faces (the tetrahedron, octahedron, icosahedron: "
            "4, 6 or 12 objects); use wachspress");
  const size_t n = P.vertices.size();
  const double d = diameter(P.vertices);
  const double tol = kBoundaryTolerance * d;
  const std::vector<Plane> planes = face_planes(P);
  std::vector<double> h(planes.size());
  for (size_t f = 0; f < planes.size(); ++f) {
    h[f] = planes[f].height(p);
    if (h[f] < -tol)
      throw InvalidInput("point " + point_text(p) + " is outside the polyhedron (beyond face " + std::to_string(f) +
                         ")");
  }
  std::vector<double> lambda(n, 0.0);
  for (size_t v = 0; v < n; ++v)
    if ((P.vertices[v] - p).norm() <= tol) {
      lambda[v] = 1.0;
      return lambda;
    }
  for (size_t f = 0; f < planes.size(); ++f) {
    if (h[f] > tol) continue;
    // On face f: its own 2D coordinates (the limit of the interior formula).
    const std::vector<int>& face = P.faces[f];
    const Frame fr = frame_of(P.vertices[face[0]], planes[f].normal);
    std::vector<Vec2> poly;
    for (int v : face) poly.push_back(fr.to2(P.vertices[v]));
    const Vec2 x = fr.to2(p);
    if (kind == PolyhedronCoordinates::wachspress) {
      const std::vector<double> w = coordinates_2d(poly, x, PolygonCoordinates::wachspress, d);
      for (size_t k = 0; k < face.size(); ++k) lambda[face[k]] = w[k];
      return lambda;
    }
    // Mean value (triangular faces): barycentric in the face.
    for (size_t k = 1; k + 1 < face.size(); ++k) {
      const std::array<Vec2, 3> tri = {poly[0], poly[k], poly[k + 1]};
      const double area = cross2(tri[1] - tri[0], tri[2] - tri[0]);
      const double l0 = cross2(tri[1] - x, tri[2] - x) / area;
      const double l1 = cross2(tri[2] - x, tri[0] - x) / area;
      const double l2 = cross2(tri[0] - x, tri[1] - x) / area;
      if (l0 < -1e-12 || l1 < -1e-12 || l2 < -1e-12) continue;
      lambda[face[0]] = std::max(l0, 0.0);
      lambda[face[k]] = std::max(l1, 0.0);
      lambda[face[k + 1]] = std::max(l2, 0.0);
      tidy(lambda);
      return lambda;
    }
  }
  if (kind == PolyhedronCoordinates::mean_value) return mean_value_3d(P, p);
  // 3D Wachspress: w_v = volume of the cone from p over the polar-dual face of v, whose corners
  // are n_f / h_f for the faces f around v (counter-clockwise from outside), fan-triangulated.
  const auto around = vertex_faces(P, planes);
  double sum = 0.0;
  for (size_t v = 0; v < n; ++v) {
    const auto& fs = around[v];
    double w = 0.0;
    const Vec3 p0 = planes[fs[0]].normal / h[fs[0]];
    for (size_t j = 1; j + 1 < fs.size(); ++j) {
      const Vec3 p1 = planes[fs[j]].normal / h[fs[j]];
      const Vec3 p2 = planes[fs[j + 1]].normal / h[fs[j + 1]];
      w += p0.dot(p1.cross(p2));
    }
    lambda[v] = w;
    sum += w;
  }
  for (double& x : lambda) x /= sum;
  tidy(lambda);
  return lambda;
}

Vec3 closest_point_in_polyhedron(const ConvexPolyhedron& P, const Vec3& p) {
  const std::vector<Plane> planes = face_planes(P);
  bool inside = true;
  for (const Plane& pl : planes) inside = inside && pl.height(p) >= 0.0;
  if (inside) return p;
  Vec3 best = P.vertices[0];
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < P.faces.size(); ++f) {
    const Vec3 c = closest_in_face(P, P.faces[f], planes[f], p);
    if ((c - p).squaredNorm() < best_d) {
      best_d = (c - p).squaredNorm();
      best = c;
    }
  }
  return best;
}

SpaceWeights<Vec3> polyhedron_weights(int n, const Vec3& p, const PolyhedronSpaceOptions& options) {
  if (!p.allFinite()) throw InvalidInput("point is not finite");
  const ConvexPolyhedron P = morphing_polyhedron(n);
  SpaceWeights<Vec3> r;
  r.point = p;
  const double tol = kBoundaryTolerance * diameter(P.vertices);
  bool outside = false;
  for (const Plane& pl : face_planes(P)) outside = outside || pl.height(p) < -tol;
  if (outside) {
    if (!options.clamp)
      throw InvalidInput("point " + point_text(p) + " is outside the morphing " +
                         (n == 4 ? std::string("tetrahedron") : "polyhedron of " + std::to_string(n) + " objects") +
                         " (vertices on the unit sphere)");
    r.point = closest_point_in_polyhedron(P, p);
    r.clamped = true;
  }
  if (n == 4) {
    const auto l = tetrahedron_coordinates(tetra(P), r.point);
    r.weights.assign(l.begin(), l.end());
  } else {
    r.weights = polyhedron_coordinates(P, r.point, options.coordinates);
  }
  return r;
}
}  // namespace mm
