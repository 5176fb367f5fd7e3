#pragma once
// Shape quality of a mesh's faces, for the tests of how well shaped a remesh is.
#include <cmath>

#include "multimorph/core/tri_mesh.h"

namespace mm::test {

//! The share of `mesh`'s faces whose shape quality 4√3 A / Σ l² (1 for an equilateral triangle, 0
//! for a needle or a cap) is below `threshold`.
inline double share_below_quality(const TriMesh& mesh, double threshold) {
  int below = 0;
  for (const Tri& t : mesh.triangles) {
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const double q = 4 * std::sqrt(3.0) * 0.5 * (b - a).cross(c - a).norm() /
                     ((b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm());
    below += q < threshold;
  }
  return static_cast<double>(below) / static_cast<double>(mesh.num_faces());
}

}  // namespace mm::test
