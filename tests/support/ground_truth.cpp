#include "support/ground_truth.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace mm::truth {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

SurfaceMesh to_cgal(const TriMesh& mesh) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  for (const Vec3& p : mesh.positions) v.push_back(sm.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const Tri& t : mesh.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return sm;
}

TriMesh from_cgal(const SurfaceMesh& sm) {
  TriMesh mesh;
  std::map<SurfaceMesh::Vertex_index, int> index;
  for (auto v : sm.vertices()) {
    index[v] = mesh.num_vertices();
    const Point& p = sm.point(v);
    mesh.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    Tri t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = index[v];
    mesh.triangles.push_back(t);
  }
  return mesh;
}

// A half-edge collapse: the edge's source point is kept, so no vertex leaves the surface.
struct SourcePlacement {
  template <typename Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
    return profile.p0();
  }
};

struct Frame {
  Vec3 centroid;
  Mat3 axes;      // rows: long axis first
  double length;  // extent along the long axis
};

Frame long_axis_frame(const TriMesh& mesh) {
  const ShapeFrame f = principal_frame(mesh);
  double lo = 1e300, hi = -1e300;
  for (const Vec3& p : mesh.positions) {
    const double x = f.axes.row(0).dot(p - f.centroid);
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  return {f.centroid, f.axes, hi - lo};
}

// A map written in the shape's long-axis frame (local coordinates: x along the axis).
Deformation in_frame(std::string name, const Frame& f, std::function<Vec3(const Vec3&)> forward,
                     std::function<Vec3(const Vec3&)> inverse) {
  auto wrap = [f](std::function<Vec3(const Vec3&)> g) {
    return [f, g = std::move(g)](const Vec3& p) -> Vec3 {
      return f.centroid + f.axes.transpose() * g(f.axes * (p - f.centroid));
    };
  };
  return {std::move(name), wrap(std::move(forward)), wrap(std::move(inverse))};
}

}  // namespace

TriMesh isotropic_copy(const TriMesh& mesh, double edge_fraction, int iterations) {
  SurfaceMesh sm = to_cgal(mesh);
  const double length = edge_fraction * bounding_box(mesh).diagonal();
  CGAL::Polygon_mesh_processing::isotropic_remeshing(faces(sm), length, sm,
                                                     CGAL::parameters::number_of_iterations(iterations));
  sm.collect_garbage();
  return from_cgal(sm);
}

TriMesh decimated_copy(const TriMesh& mesh, int vertices) {
  // 1-to-4 split at edge midpoints (points of the input's own triangles).
  TriMesh fine;
  fine.positions = mesh.positions;
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto [it, added] = midpoint.try_emplace(key, fine.num_vertices());
    if (added) fine.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
    return it->second;
  };
  for (const Tri& t : mesh.triangles) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    fine.triangles.push_back({t[0], ab, ca});
    fine.triangles.push_back({t[1], bc, ab});
    fine.triangles.push_back({t[2], ca, bc});
    fine.triangles.push_back({ab, bc, ca});
  }
  SurfaceMesh sm = to_cgal(fine);
  namespace SMS = CGAL::Surface_mesh_simplification;
  // Edges to remove: a closed triangle mesh has E = 3V - 6.
  const std::size_t edges = std::max(6, 3 * vertices - 6);
  SMS::Count_stop_predicate<SurfaceMesh> stop(edges);
  SMS::edge_collapse(sm, stop,
                     CGAL::parameters::get_cost(SMS::Edge_length_cost<SurfaceMesh>())
                         .get_placement(SMS::Bounded_normal_change_placement<SourcePlacement>()));
  sm.collect_garbage();
  return from_cgal(sm);
}

Deformation identity() {
  return {"identity", [](const Vec3& p) { return p; }, [](const Vec3& p) { return p; }};
}

Mat3 rotation_about(const Vec3& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis.normalized()).toRotationMatrix();
}

Deformation rigid_motion(const Mat3& r, const Vec3& t) {
  return {"rigid", [r, t](const Vec3& p) -> Vec3 { return r * p + t; },
          [r, t](const Vec3& p) -> Vec3 { return r.transpose() * (p - t); }};
}

Deformation bend(const TriMesh& mesh, double degrees) {
  const Frame f = long_axis_frame(mesh);
  // The long axis x goes onto a circle of radius R = L / θ centred at (0, R) in the x-y plane:
  // (x, y, z) -> ((R - y) sin(x/R), R - (R - y) cos(x/R), z); the centre x = 0 stays put.
  const double theta = degrees * std::numbers::pi / 180.0, radius = f.length / theta;
  auto forward = [radius](const Vec3& p) -> Vec3 {
    const double phi = p.x() / radius, r = radius - p.y();
    return {r * std::sin(phi), radius - r * std::cos(phi), p.z()};
  };
  auto inverse = [radius](const Vec3& q) -> Vec3 {
    const double dx = q.x(), dy = radius - q.y();
    return {radius * std::atan2(dx, dy), radius - std::hypot(dx, dy), q.z()};
  };
  return in_frame("bent " + std::to_string(static_cast<int>(degrees)) + "°", f, forward, inverse);
}

Deformation twist(const TriMesh& mesh, double degrees) {
  const Frame f = long_axis_frame(mesh);
  const double rate = degrees * std::numbers::pi / 180.0 / f.length;  // radians per unit length
  auto turn = [](const Vec3& p, double a) -> Vec3 {
    return {p.x(), std::cos(a) * p.y() - std::sin(a) * p.z(), std::sin(a) * p.y() + std::cos(a) * p.z()};
  };
  return in_frame(
      "twisted " + std::to_string(static_cast<int>(degrees)) + "°", f,
      [rate, turn](const Vec3& p) { return turn(p, rate * p.x()); },
      [rate, turn](const Vec3& q) { return turn(q, -rate * q.x()); });
}

Deformation stretch(const TriMesh& mesh, double factor) {
  const Frame f = long_axis_frame(mesh);
  char name[32];
  std::snprintf(name, sizeof name, "stretched %.2gx", factor);
  return in_frame(
      name, f,
      [factor](const Vec3& p) -> Vec3 {
        return {factor * p.x(), p.y(), p.z()};
      },
      [factor](const Vec3& q) -> Vec3 {
        return {q.x() / factor, q.y(), q.z()};
      });
}

TriMesh deformed(TriMesh mesh, const Deformation& d) {
  for (Vec3& p : mesh.positions) p = d.forward(p);
  return mesh;
}

CorrespondenceError error_statistics(std::vector<double> errors, const std::vector<double>& weights) {
  CorrespondenceError r;
  if (errors.empty()) return r;
  double sum = 0, weighted = 0, total = 0;
  for (size_t i = 0; i < errors.size(); ++i) {
    sum += errors[i];
    if (!weights.empty()) weighted += weights[i] * errors[i], total += weights[i];
  }
  r.mean = sum / static_cast<double>(errors.size());
  r.area_mean = total > 0 ? weighted / total : r.mean;
  std::sort(errors.begin(), errors.end());
  r.p95 = errors[std::min(errors.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(errors.size())))];
  r.max = errors.back();
  return r;
}

CorrespondenceError correspondence_error(const CompatibleSet& set, int original, int copy,
                                         const Deformation& copy_deformation, double diagonal) {
  std::vector<double> e;
  e.reserve(set.num_vertices());
  for (int i = 0; i < set.num_vertices(); ++i)
    e.push_back((copy_deformation.inverse(set.shapes[copy][i]) - set.shapes[original][i]).norm() / diagonal);
  return error_statistics(std::move(e), vertex_areas(TriMesh{set.shapes[original], set.triangles}));
}

std::vector<int> farthest_point_samples(const TriMesh& mesh, int count) {
  std::vector<int> chosen = {0};
  std::vector<double> distance(mesh.num_vertices(), 1e300);
  while (static_cast<int>(chosen.size()) < count) {
    int far = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      distance[v] = std::min(distance[v], (mesh.positions[v] - mesh.positions[chosen.back()]).norm());
      if (distance[v] > distance[far]) far = v;
    }
    chosen.push_back(far);
  }
  return chosen;
}

int nearest_vertex(const TriMesh& mesh, const Vec3& p) {
  int best = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if ((mesh.positions[v] - p).norm() < (mesh.positions[best] - p).norm()) best = v;
  return best;
}

}  // namespace mm::truth
