#include "multimorph/core/topology.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "multimorph/core/errors.h"

namespace mm {

DisjointSets::DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

void DisjointSets::reset(int n) {
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0);
}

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
  // Group half-edges by their undirected key (lo, hi): a counting sort by lo, then each small
  // bucket sorted by hi. Linear time; runs of equal keys are one edge.
  const size_t nh = 3 * static_cast<size_t>(nf);
  std::vector<int> bucket_start(nv + 1, 0);
  auto lo_hi = [&](size_t h) {
    const int a = mesh.triangles[h / 3][h % 3], b = mesh.triangles[h / 3][(h + 1) % 3];
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  for (size_t h = 0; h < nh; ++h) ++bucket_start[lo_hi(h).first + 1];
  std::partial_sum(bucket_start.begin(), bucket_start.end(), bucket_start.begin());
  std::vector<std::pair<int, int>> keyed(nh);  // (hi, half-edge), grouped by lo
  {
    std::vector<int> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (size_t h = 0; h < nh; ++h) {
      const auto [lo, hi] = lo_hi(h);
      keyed[fill[lo]++] = {hi, static_cast<int>(h)};
    }
  }
  topo.halfedge_edge.assign(nh, -1);
  topo.twin.assign(nh, -1);
  topo.edges.reserve(nh / 2 + 1);
  for (int lo = 0; lo < nv; ++lo) {
    const auto begin = keyed.begin() + bucket_start[lo], end = keyed.begin() + bucket_start[lo + 1];
    std::sort(begin, end);
    for (auto i = begin; i != end;) {
      auto j = i;
      while (j != end && j->first == i->first) ++j;
      const int e = static_cast<int>(topo.edges.size());
      topo.edges.push_back({lo, i->first, static_cast<int>(j - i), i->second});
      for (auto k = i; k != j; ++k) topo.halfedge_edge[k->second] = e;
      if (j - i == 2) {
        topo.twin[i->second] = (i + 1)->second;
        topo.twin[(i + 1)->second] = i->second;
      }
      i = j;
    }
  }

  // Vertex -> incident corners, by counting sort.
  topo.vertex_face_offsets.assign(nv + 1, 0);
  for (const Tri& t : mesh.triangles)
    for (int v : t) ++topo.vertex_face_offsets[v + 1];
  std::partial_sum(topo.vertex_face_offsets.begin(), topo.vertex_face_offsets.end(), topo.vertex_face_offsets.begin());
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
