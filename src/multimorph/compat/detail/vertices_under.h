#pragma once
//! Internal to the per-input moves of a remesh's vertices (follow_reference, snap_to_creases): the
//! input's own vertices under each grid face, kept as the moves change the faces, so that a move can
//! be checked where the adaptive grid measures first. The faces' sample points (ring_deviation) can
//! miss a tip narrower than a face, which a move would then cut. Not installed API.
#include <utility>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

class VerticesUnder {
 public:
  //! `map`: the input's sphere map; `directions`: this input's copy of the grid directions as they
  //! stand. All references must outlive the object.
  VerticesUnder(const TriMesh& input, const std::vector<Vec3>& map, const std::vector<Tri>& triangles,
                const std::vector<Vec3>& directions);

  //! The largest distance between an input vertex under `faces` and the point of the remesh face
  //! over it, with the grid at `directions` and the remesh at `positions`; with `sorted`, also
  //! which face each of them is under now ({face, vertex}).
  //! \pre the moves since the last resort changed `faces` only and kept their outline on the sphere
  //! (no grid triangle flipped): each vertex under them is still under one of them.
  [[nodiscard]] double deviation(const std::vector<int>& faces, const std::vector<Vec3>& directions,
                                 const std::vector<Vec3>& positions,
                                 std::vector<std::pair<int, int>>* sorted = nullptr) const;

  //! Records a kept move's new sorting (deviation's `sorted` for the same `faces`).
  void resort(const std::vector<int>& faces, const std::vector<std::pair<int, int>>& sorted);

 private:
  const TriMesh& input_;
  const std::vector<Vec3>& map_;
  const std::vector<Tri>& triangles_;
  std::vector<int> twin_;  // the grid's half-edge twins, for the walk to a vertex's face
  std::vector<std::vector<int>> under_;
};

}  // namespace mm::detail
