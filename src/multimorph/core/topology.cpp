#include "multimorph/core/topology.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>

#include "multimorph/core/errors.h"

namespace mm {

DisjointSets::DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

int DisjointSets::find(int x) {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

bool DisjointSets::unite(int x, int y) {
  x = find(x);
  y = find(y);
  if (x == y) return false;
  if (x < y) std::swap(x, y);
  parent_[x] = y;  // smaller root wins: labels come out in vertex order
  return true;
}

MeshTopology build_topology(const TriMesh& mesh) {
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || v >= nv)
        throw TopologyError("triangle " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                            " outside [0, " + std::to_string(nv) + ")");

  MeshTopology topo;
  // Sort half-edges by their undirected key; runs of equal keys are one edge.
  std::vector<std::pair<std::uint64_t, int>> keyed(3 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(mesh.triangles[f][k]);
      const auto b = static_cast<std::uint64_t>(mesh.triangles[f][(k + 1) % 3]);
      keyed[3 * f + k] = {std::min(a, b) << 32 | std::max(a, b), 3 * f + k};
    }
  }
  std::sort(keyed.begin(), keyed.end());

  topo.halfedge_edge.assign(keyed.size(), -1);
  topo.twin.assign(keyed.size(), -1);
  for (size_t i = 0; i < keyed.size();) {
    size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    const int e = static_cast<int>(topo.edges.size());
    topo.edges.push_back({static_cast<int>(keyed[i].first >> 32), static_cast<int>(keyed[i].first & 0xffffffffu),
                          static_cast<int>(j - i), keyed[i].second});
    for (size_t k = i; k < j; ++k) topo.halfedge_edge[keyed[k].second] = e;
    if (j - i == 2) {
      topo.twin[keyed[i].second] = keyed[i + 1].second;
      topo.twin[keyed[i + 1].second] = keyed[i].second;
    }
    i = j;
  }

  // Vertex -> incident corners, by counting sort.
  topo.vertex_face_offsets.assign(nv + 1, 0);
  for (const Tri& t : mesh.triangles)
    for (int v : t) ++topo.vertex_face_offsets[v + 1];
  std::partial_sum(topo.vertex_face_offsets.begin(), topo.vertex_face_offsets.end(),
                   topo.vertex_face_offsets.begin());
  topo.vertex_faces.resize(3 * static_cast<size_t>(nf));
  std::vector<int> fill(topo.vertex_face_offsets.begin(), topo.vertex_face_offsets.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) topo.vertex_faces[fill[mesh.triangles[f][k]]++] = 3 * f + k;
  return topo;
}

int connected_components(const TriMesh& mesh, std::vector<int>& label) {
  const int nv = mesh.num_vertices();
  DisjointSets sets(nv);
  std::vector<char> used(nv, 0);
  for (const Tri& t : mesh.triangles) {
    sets.unite(t[0], t[1]);
    sets.unite(t[1], t[2]);
    for (int v : t) used[v] = 1;
  }
  label.assign(nv, -1);
  std::vector<int> root_label(nv, -1);
  int count = 0;
  for (int v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    const int r = sets.find(v);
    if (root_label[r] < 0) root_label[r] = count++;
    label[v] = root_label[r];
  }
  return count;
}

}  // namespace mm
