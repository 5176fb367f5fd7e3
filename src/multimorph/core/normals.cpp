#include "multimorph/core/normals.h"

#include <cmath>
#include <numbers>

#include "multimorph/core/topology.h"

namespace mm {
namespace {

// Interior angle at corner k of triangle t.
double corner_angle(const TriMesh& mesh, const Tri& t, int k) {
  const Vec3& p = mesh.positions[t[k]];
  const Vec3 a = mesh.positions[t[(k + 1) % 3]] - p;
  const Vec3 b = mesh.positions[t[(k + 2) % 3]] - p;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

std::vector<Vec3> face_normals(const TriMesh& mesh) {
  std::vector<Vec3> normals(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Tri& t = mesh.triangles[f];
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    const double len = n.norm();
    normals[f] = len > 0.0 ? Vec3(n / len) : Vec3::Zero();
  }
  return normals;
}

std::vector<Vec3> vertex_normals(const TriMesh& mesh) {
  const std::vector<Vec3> fn = face_normals(mesh);
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      normals[mesh.triangles[f][k]] += corner_angle(mesh, mesh.triangles[f], k) * fn[f];
  for (Vec3& n : normals) n.normalize();  // Eigen leaves a zero vector as zero
  return normals;
}

std::vector<Vec3> corner_normals(const TriMesh& mesh, double crease_angle_deg) {
  const int nf = mesh.num_faces();
  const std::vector<Vec3> fn = face_normals(mesh);
  const MeshTopology topo = build_topology(mesh);
  const double cos_crease = std::cos(crease_angle_deg * std::numbers::pi / 180.0);

  // Corners of one vertex on either side of a smooth edge share a smoothing group.
  DisjointSets groups(3 * nf);
  for (int h = 0; h < 3 * nf; ++h) {
    const int t = topo.twin[h];
    if (t < h) continue;  // also skips t == -1
    const int f = h / 3;
    const int g = t / 3;
    if (fn[f].dot(fn[g]) < cos_crease) continue;  // a crease
    for (int side = 0; side < 2; ++side) {
      const int v = mesh.triangles[f][(h + side) % 3];
      for (int k = 0; k < 3; ++k)
        if (mesh.triangles[g][k] == v) groups.unite(3 * f + (h + side) % 3, 3 * g + k);
    }
  }
  std::vector<Vec3> sum(3 * static_cast<size_t>(nf), Vec3::Zero());
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * f + k;
      const int root = groups.find(c);
      sum[root] += corner_angle(mesh, mesh.triangles[f], k) * fn[f];
    }
  std::vector<Vec3> normals(3 * static_cast<size_t>(nf));
  for (int c = 0; c < 3 * nf; ++c) {
    normals[c] = sum[groups.find(c)].normalized();
    if (!normals[c].allFinite() || normals[c].squaredNorm() == 0.0) normals[c] = fn[c / 3];
  }
  return normals;
}

}  // namespace mm
