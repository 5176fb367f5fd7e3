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

struct AdaptiveGridReport {
  int passes = 0;
  double worst_error = 0.0;  //!< largest estimated deviation, as a fraction of its input's diagonal
  bool reached_tolerance = false;
};

//! A common refinement for all inputs (conforming longest-edge bisection of an icosphere): grid
//! triangles are split where any input's remesh deviates from that input's surface by more than
//! spec.epsilon x its bounding-box diagonal (measured at the input's own vertices that fall in the
//! triangle and at the edge midpoints), until all are within tolerance or spec.max_vertices is
//! reached. This is what recovers the parts a uniform grid misses (thin legs, long hoses).
[[nodiscard]] SphereGrid adaptive_grid(const std::vector<MappedSurface>& surfaces, const GridSpec& spec,
                                       AdaptiveGridReport* report = nullptr, const ProgressCallback& progress = {});

}  // namespace mm
