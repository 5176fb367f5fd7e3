#pragma once
// The triangles of one cell of the overlay (compat/overlay.cpp): a convex polygon on the sphere.
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

//! Appends to `out` the triangulation of the convex polygon `poly` (indices into `dir`, the
//! vertices' directions on the sphere, counter-clockwise seen from outside) that maximizes the
//! smallest angle (dynamic programming over the sub-polygons). The polygon is first rotated to
//! start at its smallest index, so one cell gives the same triangles wherever its trace started.
void triangulate_convex_cell(std::vector<int> poly, const std::vector<Vec3>& dir, std::vector<Tri>& out);

}  // namespace mm::detail
