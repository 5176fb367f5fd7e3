#pragma once
//! The simplification behind the progressive sphere map (not installed API): half-edge collapses
//! from a closed genus-0 mesh down to a tetrahedron, recorded so they can be undone in reverse.
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

//! Whether triangle t uses vertex x, and at which slot (0, 1 or 2; 2 when it does not).
inline bool contains(const Tri& t, int x) { return t[0] == x || t[1] == x || t[2] == x; }
inline int slot_of(const Tri& t, int x) { return t[0] == x ? 0 : (t[1] == x ? 1 : 2); }

//! One half-edge collapse u -> v; the two faces on edge uv die, u's other faces get v.
struct CollapseRecord {
  int u = -1, v = -1;
  int dead[2] = {-1, -1};
  int moved_begin = 0, moved_end = 0;  //!< range in CollapseHierarchy::moved_faces
};

//! A sequence of collapses from the full mesh down to a tetrahedron. Depends only on connectivity
//! for validity (the order was chosen from one geometry), so it can be reused for other positions.
struct CollapseHierarchy {
  std::vector<CollapseRecord> records;  //!< in collapse order
  std::vector<int> moved_faces;
  std::vector<Tri> base_triangles;  //!< every face as it reads at the base (dead faces as they died)
  std::vector<char> base_alive;     //!< #F: alive at the base (4 faces)
  int num_vertices = 0;
  int relaxed_from = -1;  //!< first record collapsed without the quality conditions

  //! Shortest edges first, in rounds; a strict phase keeps degrees <= 12 and refuses slivers and
  //! folds, then a relaxed phase takes any collapse that keeps the link condition.
  //! \pre closed, manifold, genus 0, compact. \throw SolverError if it stalls (it cannot on such a mesh).
  [[nodiscard]] static CollapseHierarchy build(const TriMesh& mesh);
};

}  // namespace mm::detail
