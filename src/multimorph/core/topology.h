#pragma once
//! Edge-based topology of a triangle mesh: unique edges, half-edge twins, vertex-face incidence.
//! Half-edge h = 3*f + k runs from triangles[f][k] to triangles[f][(k+1)%3].
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct Edge {
  int v0, v1;     //!< endpoints, v0 < v1
  int num_faces;  //!< how many triangles use this edge: 1 boundary, 2 manifold, >2 non-manifold
  int halfedge;   //!< one half-edge on it
};

//! Built once in O(F log F); read-only after.
struct MeshTopology {
  std::vector<Edge> edges;         //!< #E unique undirected edges
  std::vector<int> halfedge_edge;  //!< 3F: edge of each half-edge
  //! 3F: the opposite half-edge when the edge has exactly two faces, else -1 (boundary or
  //! non-manifold edge). twin[h] may run in the same direction as h (inconsistent orientation).
  std::vector<int> twin;
  std::vector<int> vertex_face_offsets;  //!< #V+1: CSR offsets into vertex_faces
  std::vector<int> vertex_faces;         //!< 3F: corners (3*f + k) incident to each vertex
};

//! \pre every index in [0, #V). \throw TopologyError otherwise.
[[nodiscard]] MeshTopology build_topology(const TriMesh& mesh);

//! Labels connected components (through shared vertices); returns the count. `label` gets
//! #V entries, -1 for vertices no triangle uses.
int connected_components(const TriMesh& mesh, std::vector<int>& label);

//! Union-find with path halving, a set's root its smallest element; the one union-find of the
//! library (components, welding, normals, creases, the overlay's cells).
class DisjointSets {
 public:
  explicit DisjointSets(int n = 0);
  //! n singletons again, reusing the storage.
  void reset(int n);
  int find(int x);
  //! Returns true when x and y were in different sets.
  bool unite(int x, int y);

 private:
  std::vector<int> parent_;
};

}  // namespace mm
