#pragma once
//! Non-rigid ICP: one surface deformed onto another as rigidly as possible, so that closest points
//! become correspondences also for bent, twisted or stretched shapes (Amberg, Romdhani & Vetter 2007,
//! with the as-rigid-as-possible energy of Sorkine & Alexa 2007 as the stiffness).
#include <limits>
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/measure/distance.h"

namespace mm {

struct SurfaceFitOptions {
  //! The data term's weight relative to the stiffness, stage by stage (low: nearly rigid, so the
  //! shape as a whole finds its place first; high: every part settles on the surface).
  std::vector<double> stages = {0.01, 0.05, 0.2, 1, 5, 20};
  int iterations = 5;  //!< closest points, rotations and a solve, per stage
  //! From the stage of this data weight on, the source is also pulled towards every target vertex
  //! (at its closest point on the source, found once per stage and carried with its face), so that
  //! it covers the whole target: closest points one way let a part stop short of where it should
  //! reach (a twisted neck, a bent leg's end), since nothing pulls it on. Off by default: it makes
  //! the fit's outcome hang on rounding. Measured (correspondence benchmark, the 12 bent, twisted
  //! and stretched copies, mean error, from registration's affine start): from 1: 2.34 % against
  //! 2.52 % without (the twisted camel 6.07 → 4.62 %), but the twisted dino's registered map is
  //! 0.82 % off with two threads and 3.86 % with one (from 5: 3.01 / 4.25 %; from 20: 0.80 /
  //! 3.50 %; without: 0.80 / 0.81 %). From the first stage: 3.19 % (the twisted dino 11.7 %).
  double symmetric_from = std::numeric_limits<double>::infinity();
};

//! Minimizes Σ_ij w_ij |(y_i - y_j) - R_i (x_i - x_j)|² + μ Σ_i a_i |y_i - q_i|² over the positions y
//! and per-vertex rotations R_i, with x = `start` (the source, aligned), w the cotangent weights
//! (clamped positive), a the vertex areas and q_i the closest point of y_i on `target` where the
//! normals agree (else y_i itself), plus, from stage `symmetric_from` on, μ Σ_j a_j |p_j(y) - t_j|²
//! over the target's vertices t_j and their closest points p_j on the moving source. With `guide`
//! (#V points on the target, e.g. a first correspondence from sphere maps), the first stage pulls
//! towards them instead: the fit then follows a bend that closest points from a rigid start would
//! not find. Returns y. \pre `start` has #V positions of `source`.
[[nodiscard]] std::vector<Vec3> fit_surface(const TriMesh& source, const std::vector<Vec3>& start,
                                            const TriMesh& target, const ClosestPointQuery& target_query,
                                            const std::vector<Vec3>* guide = nullptr,
                                            const SurfaceFitOptions& options = {});

}  // namespace mm
