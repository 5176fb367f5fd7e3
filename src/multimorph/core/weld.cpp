#include "multimorph/core/weld.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "multimorph/core/topology.h"

namespace mm {
namespace {

struct CellHash {
  size_t operator()(const std::array<std::int64_t, 3>& c) const {
    return static_cast<size_t>(c[0] * 73856093 ^ c[1] * 19349663 ^ c[2] * 83492791);
  }
};

}  // namespace

WeldResult weld_vertices(TriMesh& mesh, double relative_tolerance) {
  const int nv = mesh.num_vertices();
  const double tol = relative_tolerance * bounding_box(mesh).diagonal();
  DisjointSets clusters(nv);

  if (tol <= 0.0) {
    // Exact duplicates: hash the coordinates themselves.
    struct PointHash {
      size_t operator()(const Vec3& p) const {
        return std::hash<double>()(p.x()) ^ (std::hash<double>()(p.y()) * 31) ^ (std::hash<double>()(p.z()) * 131);
      }
    };
    std::unordered_map<Vec3, int, PointHash> first;
    first.reserve(nv);
    for (int v = 0; v < nv; ++v) {
      if (!mesh.positions[v].allFinite()) continue;
      auto [it, inserted] = first.try_emplace(mesh.positions[v], v);
      if (!inserted) clusters.unite(it->second, v);
    }
  } else {
    // Hash grid with cell size tol: neighbours within tol lie in the 27 surrounding cells.
    std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, CellHash> grid;
    grid.reserve(nv);
    auto cell_of = [&](const Vec3& p) {
      return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x() / tol)),
                                         static_cast<std::int64_t>(std::floor(p.y() / tol)),
                                         static_cast<std::int64_t>(std::floor(p.z() / tol))};
    };
    for (int v = 0; v < nv; ++v) {
      const Vec3& p = mesh.positions[v];
      if (!p.allFinite()) continue;
      const auto c = cell_of(p);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int u : it->second)
              if ((mesh.positions[u] - p).norm() <= tol) clusters.unite(u, v);
          }
      grid[c].push_back(v);
    }
  }

  WeldResult result;
  for (int v = 0; v < nv; ++v)
    if (clusters.find(v) != v) ++result.merged_vertices;
  if (result.merged_vertices == 0) return result;

  std::vector<Tri> kept;
  kept.reserve(mesh.triangles.size());
  for (Tri t : mesh.triangles) {
    for (int& v : t)
      if (v >= 0 && v < nv) v = clusters.find(v);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++result.dropped_faces;
      continue;
    }
    kept.push_back(t);
  }
  mesh.triangles = std::move(kept);
  // Representatives are the smallest index of each cluster, so order is kept.
  std::vector<int> new_index(nv, -1);
  int n = 0;
  for (int v = 0; v < nv; ++v) {
    if (clusters.find(v) != v) continue;  // merged away
    new_index[v] = n;
    mesh.positions[n++] = mesh.positions[v];
  }
  mesh.positions.resize(n);
  for (Tri& t : mesh.triangles)
    for (int& v : t)
      if (v >= 0 && v < nv) v = new_index[v];
  return result;
}

}  // namespace mm
