#pragma once
//! Exact landmarks for any number of them (`compat --landmarks`): a bijective warp of a sphere map
//! that puts each landmark vertex's direction exactly on its target. On the sphere any distinct
//! points can be taken to any distinct points by a homeomorphism; the warp is the flow of a smooth
//! tangent field that interpolates each landmark's move (compactly supported Wendland kernels, each
//! as wide as its landmark's neighbourhood allows), taken in steps that keep every triangle positive
//! (checked exactly). Far from its target a landmark keeps to its left and passes other landmarks
//! on their right, so two that swap places go round each other instead of colliding. Where the
//! flow has squeezed the map so that no step is possible, the map is relaxed and the flow goes on.
#include <vector>

#include "multimorph/core/progress.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/sphere_map.h"

namespace mm {

struct LandmarkWarp {
  std::vector<Vec3> directions;  //!< the warped map (bijective: every triangle positive)
  bool exact = false;            //!< every landmark's direction equals its target bit for bit
  double max_error = 0;          //!< largest angle (radians) between a landmark and its target
  //! The warp's largest distortion of a map triangle's shape: the ratio of the singular values of
  //! the linear map between the triangle before and after (1: the warp only turned and scaled it).
  double max_distortion = 1;
  int steps = 0;        //!< flow steps taken
  int relaxations = 0;  //!< times the map was relaxed where the flow had squeezed it
};

//! Warps the bijective map `directions` of `mesh` so that directions[landmarks[k]] == targets[k]
//! exactly (unit vectors, distinct). Where the flow squeezes the map so that no step is possible,
//! the map is relaxed (improve_sphere_map with `relaxation`'s energy, the landmarks held by a data
//! term) and the flow goes on. When it still stalls, the map as far as it got is returned with
//! exact = false. `progress` hears "landmarks" with the share of the way made.
//! \throw InvalidInput for counts that differ, an index out of range, a repeated landmark or target.
[[nodiscard]] LandmarkWarp warp_to_landmarks(const TriMesh& mesh, std::vector<Vec3> directions,
                                             const std::vector<int>& landmarks, const std::vector<Vec3>& targets,
                                             const SphereMapOptions& relaxation = {},
                                             const ProgressCallback& progress = {});

}  // namespace mm
