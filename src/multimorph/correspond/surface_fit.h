#pragma once
//! Non-rigid ICP: one surface deformed onto another as rigidly as possible, so that closest points
//! become correspondences also for bent, twisted or stretched shapes (Amberg, Romdhani & Vetter 2007,
//! with the as-rigid-as-possible energy of Sorkine & Alexa 2007 as the stiffness).
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/measure/distance.h"

namespace mm {

struct SurfaceFitOptions {
  //! The data term's weight relative to the stiffness, stage by stage (low: nearly rigid, so the
  //! shape as a whole finds its place first; high: every part settles on the surface), in steps of
  //! about 3. Measured against {0.01, 0.05, 0.2, 1, 5, 20} (correspondence benchmark, the 12 bent,
  //! twisted and stretched copies, mean error with the target-to-source term from 1 in both): 2.26
  //! against 2.34 %; the fit alone (its placed vertices against the truth) on the man bent 3.96 →
  //! 1.73 %, the camel bent 2.22 → 1.50 % and twisted 1.32 → 0.74 % (a hind leg no longer slides to
  //! where the other one was). Three or four iterations per stage instead of five fit worse (the man
  //! bent 2.4 %).
  std::vector<double> stages = {0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30};
  int iterations = 5;  //!< closest points, rotations and a solve, per stage
  //! From the stage of this data weight on, the source is also pulled towards every target vertex
  //! (at its closest point on the source, found once per stage and carried with its face), so that
  //! it covers the whole target: closest points one way let a part stop short of where it should
  //! reach (a twisted neck, a bent leg's end), since nothing pulls it on. Measured with the stages
  //! {0.01, 0.05, 0.2, 1, 5, 20} (correspondence benchmark, the 12 bent, twisted and stretched
  //! copies, mean error): 2.34 % against 2.52 % without (the twisted camel 6.07 → 4.62 %, the man
  //! bent 4.07 → 3.65 %). From the first stage: 3.19 % (the twisted dino 11.7 %). With the
  //! registration's continuation from one start it made the twisted dino's registered map hang on
  //! the thread count (0.82 / 3.86 %); with two (RegistrationOptions::continuation_start) it does not.
  double symmetric_from = 1;
  //! With a coarse source: the last this many stages run on the source itself, the others on the
  //! coarse one. Measured (correspondence benchmark, registration with coarse sources of 2000
  //! vertices; mean error of the 12 bent, twisted and stretched copies): 2 stages 1.82 %, 3 stages
  //! 1.90 %, every stage at full resolution 2.35 %.
  int fine_stages = 2;
};

//! A source vertex that must land on a given target point (a landmark and its match).
struct FitPin {
  int vertex = 0;
  Vec3 point = Vec3::Zero();
};

//! A coarser copy of a fit's source (e.g. from simplify_compatible): triangles over a subset of the
//! source's vertices, coarse vertex k being source vertex `vertices[k]`.
struct CoarseSource {
  std::vector<Tri> triangles;
  std::vector<int> vertices;
};

//! `mesh` simplified to about `vertices` vertices by quadric error (simplify_compatible: no triangle
//! folds in the shape or in its bijective sphere map `map`), for fit_surface's stiff stages.
[[nodiscard]] CoarseSource coarse_source(const TriMesh& mesh, const std::vector<Vec3>& map, int vertices);

//! Minimizes Σ_ij w_ij |(y_i - y_j) - R_i (x_i - x_j)|² + μ Σ_i a_i |y_i - q_i|² over the positions y
//! and per-vertex rotations R_i, with x = `start` (the source, aligned), w the cotangent weights
//! (clamped positive), a the vertex areas and q_i the closest point of y_i on `target` where the
//! normals agree (else y_i itself), plus, from stage `symmetric_from` on, μ Σ_j a_j |p_j(y) - t_j|²
//! over the target's vertices t_j and their closest points p_j on the moving source. With `guide`
//! (#V points on the target, e.g. a first correspondence from sphere maps), the first stage pulls
//! towards them instead: the fit then follows a bend that closest points from a rigid start would
//! not find. With `coarse`, all but the last `fine_stages` stages run on it, and its positions and
//! rotations are carried to every source vertex for the last ones. `pins` add kPinWeight times a
//! vertex's data term pulling each pinned vertex onto its point, in every stage (on the coarse
//! source: its vertex nearest the pinned one, onto the point moved by their offset). Returns y.
//! \pre `start` has #V positions of `source`. \throw InvalidInput for a guide, coarse source or pin
//! that does not fit the source.
[[nodiscard]] std::vector<Vec3> fit_surface(const TriMesh& source, const std::vector<Vec3>& start,
                                            const TriMesh& target, const ClosestPointQuery& target_query,
                                            const std::vector<Vec3>* guide = nullptr,
                                            const SurfaceFitOptions& options = {}, const CoarseSource* coarse = nullptr,
                                            const std::vector<FitPin>& pins = {});

}  // namespace mm
