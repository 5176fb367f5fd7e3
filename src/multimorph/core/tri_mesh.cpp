#include "multimorph/core/tri_mesh.h"

#include <cmath>
#include <limits>

namespace mm {

BoundingBox bounding_box(const TriMesh& mesh) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(inf);
  Vec3 hi = Vec3::Constant(-inf);
  for (const Vec3& p : mesh.positions) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (lo.x() > hi.x()) return {};
  return {lo, hi};
}

double surface_area(const TriMesh& mesh) {
  double area = 0.0;
  for (const Tri& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    area += 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
  }
  return area;
}

std::vector<double> vertex_areas(const TriMesh& mesh) {
  std::vector<double> area(mesh.positions.size(), 0.0);
  for (const Tri& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    const double third = 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm() / 3;
    for (int v : t) area[v] += third;
  }
  return area;
}

Vec3 face_barycentric(const TriMesh& mesh, int face, const Vec3& point) {
  const Tri& t = mesh.triangles[face];
  const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (!(nn > 0)) return Vec3::Constant(1.0 / 3);
  // Each corner's weight: the signed area of the sub-triangle opposite it, over the face's.
  const Vec3 bary =
      Vec3(n.dot((c - b).cross(point - b)), n.dot((a - c).cross(point - c)), n.dot((b - a).cross(point - a))) / nn;
  const Vec3 clamped = bary.cwiseMax(0.0);
  return clamped.sum() > 0 ? Vec3(clamped / clamped.sum()) : Vec3::Constant(1.0 / 3);
}

double signed_volume(const TriMesh& mesh) {
  // Sum of signed tetrahedra (origin, a, b, c); relative to the box centre for accuracy.
  const Vec3 o = bounding_box(mesh).center();
  double six_v = 0.0;
  for (const Tri& t : mesh.triangles) {
    six_v += (mesh.positions[t[0]] - o).dot((mesh.positions[t[1]] - o).cross(mesh.positions[t[2]] - o));
  }
  return six_v / 6.0;
}

int remove_unused_vertices(TriMesh& mesh) {
  std::vector<int> new_index(mesh.positions.size(), -1);
  for (const Tri& t : mesh.triangles)
    for (int v : t) new_index[v] = 0;
  int n = 0;
  for (size_t v = 0; v < new_index.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = n;
    mesh.positions[n++] = mesh.positions[v];
  }
  const int removed = mesh.num_vertices() - n;
  mesh.positions.resize(n);
  for (Tri& t : mesh.triangles)
    for (int& v : t) v = new_index[v];
  return removed;
}

void append(TriMesh& mesh, const TriMesh& other) {
  const int offset = mesh.num_vertices();
  mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
  mesh.triangles.reserve(mesh.triangles.size() + other.triangles.size());
  for (const Tri& t : other.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

}  // namespace mm
