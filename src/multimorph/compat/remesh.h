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
                                                   const std::vector<Tri>& triangles,
                                                   const std::vector<Vec3>& positions,
                                                   const std::vector<Vec3>& directions);

}  // namespace mm
