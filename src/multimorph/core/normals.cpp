#include "multimorph/core/normals.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

#include "multimorph/core/errors.h"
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

// Two fan entries of one edge (v, u): from two different corners, and not a degenerate edge (v, v).
bool ends_differ(const std::pair<int, int>& a, const std::pair<int, int>& b, int v) {
  return a.second != b.second && a.first != v;
}

}  // namespace

std::vector<Vec3> face_normals(const TriMesh& mesh) {
  std::vector<Vec3> normals(mesh.triangles.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, normals.size(), 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t f = range.begin(); f != range.end(); ++f) {
      const Tri& t = mesh.triangles[f];
      const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
      const double len = n.norm();
      normals[f] = len > 0.0 ? Vec3(n / len) : Vec3::Zero();
    }
  });
  return normals;
}

std::vector<Vec3> vertex_normals(const TriMesh& mesh) {
  const std::vector<Vec3> fn = face_normals(mesh);
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) normals[mesh.triangles[f][k]] += corner_angle(mesh, mesh.triangles[f], k) * fn[f];
  for (Vec3& n : normals) n.normalize();  // Eigen leaves a zero vector as zero
  return normals;
}

CornerNormalGroups corner_normal_groups(const TriMesh& mesh, double crease_angle_deg) {
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || v >= nv)
        throw TopologyError("triangle " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                            " outside [0, " + std::to_string(nv) + ")");
  const std::vector<Vec3> fn = face_normals(mesh);
  const double cos_crease = std::cos(crease_angle_deg * std::numbers::pi / 180.0);

  // The corners of each vertex (CSR, a counting sort: corners in increasing order).
  const size_t nc = 3 * static_cast<size_t>(nf);
  std::vector<int> start(nv + 1, 0), corners(nc);
  for (const Tri& t : mesh.triangles)
    for (int v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t c = 0; c < nc; ++c) corners[fill[mesh.triangles[c / 3][c % 3]]++] = static_cast<int>(c);
  }

  // Two corners of v share a group across an edge (v, u) that exactly two faces use and whose
  // dihedral angle is below the crease angle (the edge's faces are all in v's fan). Vertices are
  // processed in chunks in parallel; a chunk numbers its groups from 0 and keeps their normals,
  // then the chunks' counts give each chunk its offset.
  constexpr int kChunk = 4096;
  const int chunks = (nv + kChunk - 1) / kChunk;
  std::vector<std::vector<Vec3>> chunk_normals(chunks);
  CornerNormalGroups out;
  out.corner_group.assign(nc, -1);
  tbb::parallel_for(0, chunks, [&](int chunk) {
    std::vector<std::pair<int, int>> ends;  // (other vertex of an edge at v, local corner)
    DisjointSets groups_of_corners;         // reused per vertex: a group's root is its first corner
    std::vector<int> group;
    std::vector<Vec3> sum;
    std::vector<Vec3>& normals = chunk_normals[chunk];
    for (int v = chunk * kChunk; v < std::min(nv, (chunk + 1) * kChunk); ++v) {
      const int first = start[v], d = start[v + 1] - first;
      ends.clear();
      for (int i = 0; i < d; ++i) {
        const int c = corners[first + i], k = c % 3;
        const Tri& t = mesh.triangles[c / 3];
        ends.push_back({t[(k + 1) % 3], i});
        ends.push_back({t[(k + 2) % 3], i});
      }
      std::sort(ends.begin(), ends.end());
      groups_of_corners.reset(d);
      const auto find = [&](int x) { return groups_of_corners.find(x); };
      for (size_t r = 0; r < ends.size();) {
        size_t e = r;
        while (e < ends.size() && ends[e].first == ends[r].first) ++e;
        if (e - r == 2 && ends_differ(ends[r], ends[r + 1], v)) {
          const int i = ends[r].second, j = ends[r + 1].second;
          if (fn[corners[first + i] / 3].dot(fn[corners[first + j] / 3]) >= cos_crease) {
            groups_of_corners.unite(i, j);
          }
        }
        r = e;
      }
      sum.assign(d, Vec3::Zero());
      for (int i = 0; i < d; ++i) {
        const int c = corners[first + i];
        sum[find(i)] += corner_angle(mesh, mesh.triangles[c / 3], c % 3) * fn[c / 3];
      }
      // Groups in the order of their first corner; a group summing to zero splits into its corners.
      group.assign(d, -1);
      for (int i = 0; i < d; ++i) {
        const int root = find(i), c = corners[first + i];
        const Vec3 n = sum[root].normalized();
        const bool usable = n.allFinite() && n.squaredNorm() > 0.0;
        if (usable && root != i) {
          out.corner_group[c] = group[root];
          continue;
        }
        group[i] = out.corner_group[c] = static_cast<int>(normals.size());
        normals.push_back(usable ? n : fn[c / 3]);
      }
    }
  });
  std::vector<int> offset(chunks + 1, 0);
  for (int chunk = 0; chunk < chunks; ++chunk)
    offset[chunk + 1] = offset[chunk] + static_cast<int>(chunk_normals[chunk].size());
  out.normals.resize(offset[chunks]);
  tbb::parallel_for(0, chunks, [&](int chunk) {
    std::copy(chunk_normals[chunk].begin(), chunk_normals[chunk].end(), out.normals.begin() + offset[chunk]);
    for (int i = start[chunk * kChunk]; i < start[std::min(nv, (chunk + 1) * kChunk)]; ++i)
      out.corner_group[corners[i]] += offset[chunk];
  });
  return out;
}

std::vector<Vec3> corner_normals(const TriMesh& mesh, double crease_angle_deg) {
  const CornerNormalGroups groups = corner_normal_groups(mesh, crease_angle_deg);
  std::vector<Vec3> normals(groups.corner_group.size());
  for (size_t c = 0; c < normals.size(); ++c) normals[c] = groups.normals[groups.corner_group[c]];
  return normals;
}

}  // namespace mm
