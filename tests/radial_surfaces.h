#pragma once
// Star-shaped test surfaces with their radial sphere maps (a map known exactly).
#include <vector>

#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/tri_mesh.h"

namespace mm::test {

// A surface and its sphere map: vertex i at direction i.
struct Radial {
  TriMesh mesh;
  std::vector<Vec3> directions;
};

// An icosphere of `level` scaled per axis (an ellipsoid), mapped radially.
inline Radial ellipsoid(int level, const Vec3& radii) {
  const SphereGrid g = ico_grid(level);
  Radial r{g.mesh(), g.directions};
  for (Vec3& p : r.mesh.positions) p = p.cwiseProduct(radii);
  return r;
}

}  // namespace mm::test
