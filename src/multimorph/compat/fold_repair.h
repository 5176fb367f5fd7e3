#pragma once
//! Fold repair of a remesh (REFERENCE §2 step 4): where a grid triangle folds on the surface.
#include <vector>

#include "multimorph/compat/remesh.h"

namespace mm {

struct FoldRepairReport {
  int folded_before = 0, folded_after = 0;  //!< folded remesh faces
  int moved = 0;                            //!< vertex moves made
  std::vector<int> still_folded;            //!< the faces folded after the repair
};

//! Unfolds a remesh of one input: moves the vertices of folded faces within their grid rings on the
//! sphere (this input's copy of the grid directions only, so the grid stays a valid spherical
//! triangulation) to where fewer of their faces fold, each position sampled on the surface again.
//! Folds come from the piecewise-linear map: where its Jacobian jumps across an input edge by more
//! than the map's own scale (thin, anisotropic parts), a grid triangle that straddles the edge folds
//! however small it is; moving a corner across the edge or along it removes that. The correspondence
//! moves by less than one grid ring, and only there. A move may not take a ring further from the
//! surface (at face centres and edge midpoints) than `tolerance` or than it was. `pinned` vertices
//! (the landmarks' grid vertices; empty: none) never move.
FoldRepairReport repair_folds(const MappedSurface& surface, const SphereLocator& locator,
                              const std::vector<Tri>& triangles, double tolerance, std::vector<Vec3>& directions,
                              std::vector<Vec3>& positions, const std::vector<char>& pinned = {});

}  // namespace mm
