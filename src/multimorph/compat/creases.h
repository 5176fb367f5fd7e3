#pragma once
//! Sharp edges in method A's remesh. A common grid knows nothing of any input's creases, so a
//! remesh cuts across them (a cube's edges come out bevelled). Each input's copy of the grid
//! directions can move, though (as the fold repair moves them): where an input's crease crosses a
//! grid edge, the edge's nearer corner is put on the crease. Two consecutive crossings lie on one
//! grid triangle, so the corners put on the crease are joined by grid edges: the remesh follows the
//! crease with its own edges, at the grid's resolution, and the correspondence moves by less than a
//! grid edge, only there.
#include <vector>

#include "multimorph/compat/remesh.h"

namespace mm {

struct CreaseSnapReport {
  int sharp_edges = 0;       //!< input edges whose faces meet at more than the crease angle
  int creases = 0;           //!< connected sets of them
  int rejected_creases = 0;  //!< creases whose moves took the remesh further from the surface (undone)
  int crossings = 0;         //!< grid edges their arcs cross
  int snapped = 0;           //!< grid vertices put on a crease
};

//! Puts grid vertices on the sharp edges (dihedral angle above `crease_angle_deg`) of `surface`, and
//! the grid vertex nearest to each corner or end of a crease on it. `directions` is this input's
//! copy of the grid's directions (\pre a bijective map of `triangles`) and `positions` its remesh
//! (sample_surface at `directions`; `locator` locates in surface's map); a moved vertex is sampled
//! again. A vertex moves only where no grid triangle flips and no remesh face degenerates, and a
//! crease's moves are undone when they take its faces further from the surface on average, or at
//! worst beyond `tolerance` (ring_deviation, distances). Returns, per vertex, whether it was put on
//! a crease. Where two vertices on a crease are opposite corners of a grid quad whose third and
//! fourth corners cannot move onto it, the crease keeps a short bevel there. `pinned` vertices (the
//! landmarks' grid vertices; empty: none) never move.
[[nodiscard]] std::vector<char> snap_to_creases(const MappedSurface& surface, const SphereLocator& locator,
                                                const std::vector<Tri>& triangles, double crease_angle_deg,
                                                double tolerance, std::vector<Vec3>& directions,
                                                std::vector<Vec3>& positions, CreaseSnapReport* report = nullptr,
                                                const std::vector<char>& pinned = {});

}  // namespace mm
