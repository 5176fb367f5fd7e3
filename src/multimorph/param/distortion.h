#pragma once
//! Distortion of a spherical map: how much it changes areas and angles, triangle by triangle.
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! Area ratio of a triangle = (its spherical area / 4π) / (its surface area / total surface area):
//! 1 where the map preserves the area share. Quasi-conformal ratio = σ_max/σ_min of the linear map
//! from the surface triangle to its chord triangle on the sphere: 1 where it preserves angles.
//! Triangles of zero surface area, or of zero or negative spherical area, are left out of the
//! ratios (and counted).
struct SphereMapDistortion {
  double mean_log_area_ratio = 0;  //!< Σ A_t |log ratio_t| / Σ A_t, A_t = surface area
  double min_area_ratio = 0;
  double max_area_ratio = 0;
  double mean_qc = 0;              //!< Σ A_t qc_t / Σ A_t
  double max_qc = 0;
  double min_spherical_area = 0;   //!< smallest spherical triangle area (steradians), may be <= 0
  int skipped = 0;                 //!< triangles left out of the ratios
};

//! \pre directions.size() == mesh.num_vertices(), unit vectors; indices valid.
[[nodiscard]] SphereMapDistortion sphere_map_distortion(const TriMesh& mesh, const std::vector<Vec3>& directions);

//! Per-triangle area ratios (#F; NaN where left out, as above).
[[nodiscard]] std::vector<double> area_ratios(const TriMesh& mesh, const std::vector<Vec3>& directions);

}  // namespace mm
