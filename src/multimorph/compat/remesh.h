#pragma once
//! Compatible remeshing on a common sphere grid (REFERENCE §2 steps 3-4).
#include <vector>

#include "multimorph/compat/point_location.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/progress.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

//! One input of the remesher: a surface and its sphere map (a unit vector per vertex, bijective).
struct MappedSurface {
  const TriMesh* mesh;
  const std::vector<Vec3>* directions;
};

//! The surface point of `surface` at each direction: locate the direction in the sphere map and
//! interpolate the triangle's surface corners with the same barycentric coordinates.
[[nodiscard]] std::vector<Vec3> sample_surface(const MappedSurface& surface, const SphereLocator& locator,
                                               const std::vector<Vec3>& directions);

//! `surface` remeshed with the grid's connectivity: vertex i is the surface point at grid
//! direction i. \pre the sphere map is bijective.
[[nodiscard]] TriMesh remesh(const MappedSurface& surface, const SphereGrid& grid);

//! A face whose normal_agreement is below this is folded: more than 90° (by 1e-6°) from the
//! surface. Exactly 90°, as a remesh face across a cube's edge can be, is no fold.
inline constexpr double kFoldCosine = -1.7e-8;

//! Per remesh face, the cosine between its normal and the normal of the input face under its centre
//! (the centre of its corners' directions): below 0 the face is folded, turned more than 90° from the surface.
//! Degenerate faces get 1 (no direction to compare). \pre positions and directions index the same vertices.
[[nodiscard]] std::vector<double> normal_agreement(const TriMesh& input, const SphereLocator& locator,
                                                   const std::vector<Tri>& triangles, const std::vector<Vec3>& positions,
                                                   const std::vector<Vec3>& directions);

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
//! surface (at face centres and edge midpoints) than `tolerance` or than it was.
FoldRepairReport repair_folds(const MappedSurface& surface, const SphereLocator& locator, const std::vector<Tri>& triangles,
                              double tolerance, std::vector<Vec3>& directions, std::vector<Vec3>& positions);

struct AdaptiveGridReport {
  int passes = 0;
  int fold_rounds = 0;  //!< passes that split where a remesh stayed folded after repair_folds
  double worst_error = 0.0;  //!< largest estimated deviation, as a fraction of its input's diagonal
  bool reached_tolerance = false;
};

//! A common refinement for all inputs (conforming longest-edge bisection of an icosphere): grid
//! triangles are split where any input's remesh deviates from that input's surface by more than
//! spec.epsilon x its bounding-box diagonal (measured at the input's own vertices that fall in the
//! triangle and at the edge midpoints), until all are within tolerance or spec.max_vertices is
//! reached. This is what recovers the parts a uniform grid misses (thin legs, long hoses). Then,
//! when `refine_folds`, for a few rounds also where an input's remesh stays folded after repair_folds.
[[nodiscard]] SphereGrid adaptive_grid(const std::vector<MappedSurface>& surfaces, const GridSpec& spec,
                                       AdaptiveGridReport* report = nullptr, const ProgressCallback& progress = {},
                                       bool refine_folds = true);

}  // namespace mm
