#pragma once
//! Compatible simplification: reduce a compatible set (with its common sphere map) by half-edge
//! collapses that are good for every shape at once — Garland–Heckbert quadric error summed over
//! the shapes, each relative to its bounding-box diagonal — rejecting any collapse that breaks
//! the mesh (link condition), flips a triangle on the sphere (the map stays bijective) or flips or
//! degenerates a triangle in any shape. Supermeshes need it: they are many times their inputs.
#include <vector>

#include "multimorph/core/compatible_set.h"

namespace mm {

struct SimplifyOptions {
  int target_vertices = 0;  //!< stop at this many vertices (0: no count target)
  //! Stop before a collapse whose error exceeds this, as a fraction of the shapes' diagonals
  //! (the root of the summed relative quadric error; infinity: only the count matters). The
  //! default only removes what changes no shape: coincident vertices and zero-area cells of
  //! degenerate overlays, vertices inside flat regions of every shape.
  double max_error = 1e-12;
  //! #V, or empty: vertices that are never collapsed away (others may be collapsed into them), such as
  //! the landmarks' vertices.
  std::vector<char> keep;
};

struct SimplifyReport {
  int vertices_before = 0, vertices_after = 0;
  double worst_error = 0;  //!< the largest error of a collapse made (same unit as max_error)
};

//! Simplifies `set` and its sphere map `directions` (#V, one per vertex) in place. With `kept`: each
//! vertex after, its index before (a collapse keeps the positions of the vertex it keeps).
void simplify_compatible(CompatibleSet& set, std::vector<Vec3>& directions, const SimplifyOptions& options = {},
                         SimplifyReport* report = nullptr, std::vector<int>* kept = nullptr);

}  // namespace mm
