#pragma once
//! Alignment of independent sphere maps, so that similar shapes correspond sensibly (the cow's
//! head with the horse's head). Every function here keeps a bijective map bijective.
#include <Eigen/Core>
#include <vector>

#include "multimorph/core/rotation.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/sphere_map.h"

namespace mm {

//! Area-weighted principal axes of the surface as the rows of a rotation (det = +1), largest
//! variance first; each axis's sign chosen so the surface's third moment along it is positive,
//! which makes the frame follow the shape under rotation. Also returns the area centroid.
struct ShapeFrame {
  Vec3 centroid;
  Mat3 axes;  //!< rows: principal directions
};
[[nodiscard]] ShapeFrame principal_frame(const TriMesh& mesh);

//! The rotation R minimizing Σ w_i |R from_i - to_i|² (weighted Kabsch, det R = +1).
[[nodiscard]] Mat3 fit_rotation(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                const std::vector<double>& weights);

//! The frame a map is aligned in.
enum class AlignFrame {
  World,  //!< the shape's own axes about its centroid: inputs modelled in one frame (all upright) correspond as they
          //!< stand
  Principal,  //!< the shape's principal frame: inputs in arbitrary orientations; a rotated copy gets the same map
};

//! Rotates the map so that each vertex's map direction best matches the direction of its
//! position about the centroid, in `frame` (area-weighted Kabsch). Two shapes that look alike in
//! that frame then get maps that agree.
[[nodiscard]] std::vector<Vec3> align_to_shape(const TriMesh& mesh, const std::vector<Vec3>& directions,
                                               AlignFrame frame = AlignFrame::World);

struct LandmarkFit {
  std::vector<Vec3> directions;  //!< the aligned map
  double max_error = 0.0;        //!< largest angle (radians) between a landmark and its target
  bool exact = false;            //!< every landmark's direction equals its target bit for bit
  double max_distortion = 1.0;   //!< the warp's largest distortion of a map triangle (LandmarkWarp)
};

//! Where fit_landmarks starts.
enum class LandmarkStart {
  //! The map in its own frame: a rotation (one landmark: the shortest; more: least squares), for
  //! two or three landmarks a Möbius transformation that matches them (taken only as far as it
  //! keeps every triangle positive), then the warp.
  Align,
  //! The map corresponds already (registered to the targets' map): the warp alone, since a rotation
  //! or a Möbius fitted to the landmarks' misses would move the whole correspondence with them.
  AsIs,
};

//! `--landmarks`: moves the map so that the directions of `landmarks` (vertex indices of `mesh`)
//! land exactly on `targets` (unit vectors, e.g. the reference input's landmark directions), from
//! `start`, then by warp_to_landmarks for what is left (`relaxation`: the energy of its
//! relaxations). The result is always bijective; exact unless the warp stalled.
//! \throw InvalidInput on a bad index, a count mismatch or a repeated landmark.
[[nodiscard]] LandmarkFit fit_landmarks(const TriMesh& mesh, const std::vector<Vec3>& directions,
                                        const std::vector<int>& landmarks, const std::vector<Vec3>& targets,
                                        LandmarkStart start = LandmarkStart::Align,
                                        const SphereMapOptions& relaxation = {}, const ProgressCallback& progress = {});

}  // namespace mm
