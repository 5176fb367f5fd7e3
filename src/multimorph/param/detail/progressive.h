#pragma once
//! The progressive sphere map (not installed API): coarse to fine along a collapse hierarchy.
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/detail/collapse_hierarchy.h"
#include "multimorph/param/detail/stretch.h"

namespace mm::detail {

//! Coarse-to-fine embedding along `hierarchy` (vertex splits in reverse collapse order), minimizing
//! the stretch energy at every level. Bijective by construction: every position change is checked
//! with the exact orientation predicate. \throw SolverError when a split cannot be placed.
[[nodiscard]] std::vector<Vec3> progressive_embedding(const TriMesh& mesh, const CollapseHierarchy& hierarchy,
                                                      const StretchOptions& options, StretchStats& stats);

}  // namespace mm::detail
