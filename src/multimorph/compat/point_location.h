#pragma once
//! Point location in a spherical triangulation (REFERENCE §2 step 3): for a direction, the
//! triangle of a sphere map that contains it and its barycentric coordinates, consistent with
//! great-arc edges. A ray from the centre is cast against the flat chord triangles (Embree), then
//! the answer is confirmed in double precision with exact orientation tests, walking to a
//! neighbour where single precision was not enough. Every direction is located.
#include <memory>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct SphereLocation {
  int face = -1;  //!< containing triangle
  Vec3 bary;      //!< barycentric coordinates w.r.t. its corners, >= 0, sum 1
};

//! Barycentric coordinates of the point where the ray from the centre along `d` meets the flat
//! chord triangle (a, b, c): ratios of the three sub-determinants, clamped to the triangle
//! (a degenerate sliver gives its centroid). The convention every sampling of a map follows.
[[nodiscard]] Vec3 chord_barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

class SphereLocator {
 public:
  //! \pre `directions` (unit vectors) is a bijective sphere map of `triangles`: every det > 0.
  SphereLocator(const std::vector<Tri>& triangles, const std::vector<Vec3>& directions);
  ~SphereLocator();
  SphereLocator(SphereLocator&&) noexcept;
  SphereLocator& operator=(SphereLocator&&) noexcept;

  //! The triangle containing direction `d` (need not be unit length, must be non-zero). Ties on
  //! an edge or vertex pick one of the triangles that share it.
  [[nodiscard]] SphereLocation locate(const Vec3& d) const;

  //! All of them, in parallel.
  [[nodiscard]] std::vector<SphereLocation> locate(const std::vector<Vec3>& ds) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mm
