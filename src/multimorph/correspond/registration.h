#pragma once
//! Registration on the sphere (REFERENCE §12): sphere maps of N inputs in which corresponding surface
//! points share a sphere point. One input is the reference, chosen from the set, not from its order
//! (reference_input); its map is made and aligned to its shape. Every other input is then oriented
//! to it in space (shape ICP from several starts, the frame as it stands preferred), and its map is
//! made coarse to fine with a data term pulling each of its vertices to the reference's sphere point
//! of the corresponding surface point (found by a non-rigid fit where the shapes differ by a bend,
//! then refined with the registered correspondence as the fit's guide) — bijective by construction
//! and checked exactly, as every map.
#include <string>
#include <vector>

#include "multimorph/core/progress.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/correspond/similarity.h"
#include "multimorph/correspond/surface_fit.h"
#include "multimorph/param/sphere_map.h"
namespace mm {

struct RegistrationOptions {
  //! Search orientations of each input (modelled in different frames: rotated, facing the other way,
  //! lying on its side). Without it each input is aligned to the reference as it stands.
  bool orientation_search = true;
  //! Another orientation is taken only when its residual is below this share of the residual of the
  //! input as it stands (inputs modelled in one frame keep it).
  double orientation_margin = 0.8;
  //! Inputs are matched (turned, warped) only when alike: their shapes at most this far apart after
  //! the best alignment (RMS, a fraction of the reference's diagonal). Measured: re-triangulated,
  //! bent, twisted and stretched copies 0.06-2.1 %; a cow and a bull 4.2 %; the thesis's objects
  //! 4.2-13 %. Different shapes keep their own maps, each aligned to its shape as it stands.
  double max_shape_residual = 0.03;
  //! Inputs at most this far from the reference after the best similarity (RMS, a fraction of its
  //! diagonal) are taken for one surface: their closest points are the correspondence, without the
  //! non-rigid fit (fit_surface) that bent, twisted or stretched copies need. Measured on the
  //! correspondence benchmark's copies: re-triangulated and turned ones 0.03-0.11 % (an alignment
  //! within four times this is refined by 50 more iterations: the man turned 137° 0.39 → 0.067 %),
  //! bent, twisted and stretched ones 1.2-2.9 %.
  double one_surface_residual = 0.0025;
  //! Inputs that need the non-rigid fit start it from the best affine map of their aligned shape
  //! onto the reference when that map's residual is below this share of the similarity's (a shape
  //! stretched or sheared as a whole; the fit's stiffness resists stretching). Measured (residual,
  //! % of the diagonal, similarity → affine): the stretched copies 1.7-2.2 → 0.08-0.16, the bent
  //! camel 1.83 → 1.43 (taken), the other bent and the twisted copies 2-17 % lower (kept as they
  //! were). Correspondence benchmark, mean error: the stretched camel 3.65 → 1.71 %, the G
  //! 1.81 → 0.75 %, the man 3.26 → 1.89 %, the dino 1.51 → 1.33 %.
  double affine_margin = 0.8;
  //! ... and from the best quadratic map of it (a bend or a twist of the shape as a whole) when that
  //! map's residual is below affine_margin of the better of the similarity's and the affine map's.
  //! Measured (correspondence benchmark, mean error / p95 % of the diagonal, without → with): the
  //! camel bent 1.97 / 5.82 → 0.68 / 1.75, the man bent 1.18 / 4.39 → 0.75 / 1.60, the dino bent
  //! 0.55 → 0.35, the bent G 4.87 → 4.22; twisted: the camel 0.47 → 0.40, the man 0.64 → 0.46, the
  //! dino 0.45 → 0.39, the G 0.81 → 0.84; the stretched copies keep their affine starts. The twisted
  //! camel's registration 3.9 → 1.8 s, the others up to 0.7 s slower.
  bool quadratic_start = true;
  //! Inputs that needed the non-rigid fit (bent, twisted, stretched) are refined this many times:
  //! the registered correspondence guides a new fit, and the map is pulled onto its closest points.
  //! Measured (correspondence benchmark, mean error with 0 / 1 / 2 / 3 rounds): the twisted G 1.68 /
  //! 1.34 / 1.12 / 0.96 %, the bent dino 1.95 / 1.56 / 1.25 / 1.03 %, the stretched G 2.32 / 1.97 /
  //! 1.82 / 1.76 %; each round about 0.3-0.6 s on those 4-8k-vertex copies.
  int refinements = 3;
  //! Inputs with at least twice this many vertices run the fit's stiff stages on a copy simplified
  //! to this many (SurfaceFitOptions::fine_stages; 0: every stage at full resolution). Measured
  //! (correspondence benchmark, the 12 bent, twisted and stretched copies, 11 of whose registered
  //! inputs have ≥ 4000 vertices): mean error 2.35 → 1.82 % (the twisted camel 6.39 → 1.88 %, the
  //! man bent 3.90 → 2.77 %; worse: the bent G 4.39 → 4.55 %, the twisted dino 1.73 → 1.88 %);
  //! registration of the bent camel 2.87 → 1.52 s, of the bent man 6.09 → 4.86 s. Coarse copies of
  //! 1000 vertices: 1.79 %, of 3000: 1.82 % (different cases gain; the bent dino 0.69 / 0.58 %).
  int coarse_fit_vertices = 2000;
  //! Each warped map is first its targets themselves, untangled where they fold
  //! (untangle_sphere_map); the map is made coarse to fine with the targets (below) only where the
  //! folds do not open or the map would be distorted beyond max_distortion_ratio. Measured
  //! (correspondence benchmark, mean error): the 12 re-triangulated and turned copies 0.16-2.16 →
  //! 0.16-0.52 % (mean 0.89 → 0.31 %; the dino's remesh 1.96 → 0.32 %, the man's decimated copy
  //! 2.16 → 0.16 %), the 12 bent, twisted and stretched ones 1.82 → 1.10 % on average (the twisted
  //! camel 1.88 → 0.48 %, the man bent 2.77 → 1.19 %; the bent G 4.55 → 4.87 %).
  bool untangle = true;
  //! ... under a pull on its targets this many times as strong for a copy of one surface as for a
  //! fitted input, on maps that weigh angles (α ≥ 1: the adaptive grid's α 10): a copy's targets are
  //! its correspondence as they stand (closest points after the similarity), where a fitted input's
  //! are only as good as its fit and the distortion may smooth them. Under the weaker pull an
  //! untangled region flows off its targets as a whole (the camel's leg slid along its length),
  //! which the pull after it does not bring back. Where the folds do not open under it, they are
  //! untangled under the weaker pull. Measured (the camel's decimated copy registered to its
  //! remesh, outputs' mean error): 1x 0.50 %, 10x 0.38 %, 30x 0.30 %, 100x 0.36 %; correspondence
  //! benchmark, the 12 one-surface copies: mean 0.137 → 0.113 %, p95 0.568 → 0.445 % (100x took
  //! the man's remesh 0.13 → 0.17 %). On fitted inputs 10x took the twisted man 0.41 → 1.07 %; on
  //! area-equalizing maps (α 0.1, the uniform grids') the folds of three of five camel and man
  //! copies on ico:5 did not open under 30x, and the other two came out no closer (0.220 → 0.232 %,
  //! 0.152 → 0.154 %): both keep the weaker pull.
  double one_surface_untangling = 30;
  //! A map whose first pull towards its targets is trapped (targets missed by far, or a map
  //! distorted beyond max_distortion_ratio) is made again with the pull this much weaker and pulled
  //! harder in steps of ten (a continuation); a second continuation from ten times weaker again
  //! runs beside it, and the map that meets its targets better is kept. Where a weak pull lands is
  //! a matter of rounding: on the twisted dino the continuation from 0.01 ended 0.024 rad (RMS) from
  //! its targets on one thread and 0.11 rad on two (registered map 0.69 or 1.17 % off the truth);
  //! the one from 0.001 ended at 0.022 rad on both.
  double continuation_start = 0.01;
  //! The non-rigid stage: each input's map remade with a data term. Without it, maps are only turned.
  bool warp = true;
  //! The warp is kept only where the correspondence is consistent: at most this share of the input's
  //! triangles folded when each vertex is put at its target (measured: re-triangulated, bent and
  //! stretched copies 2-16 %, different shapes 45-53 %)...
  double max_targets_folded = 0.3;
  //! ... and the map's distortion energy grows at most this much (copies 1.2-10x; a bull matched to a
  //! cow 42x, a bowling pin to a mushroom 18x, where the remesh then folds 2.6-3.6 % of its area).
  double max_distortion_ratio = 12;
  //! How every map is made; the data term (targets) is set by registration.
  SphereMapOptions sphere_map;
  //! How the non-rigid fit runs (its coarse source is set by coarse_fit_vertices).
  SurfaceFitOptions fit;
  //! Landmarks (`--landmarks`): per input, vertex indices, the k-th of each input matching the k-th
  //! of every other (empty: none). The non-rigid fit pins each input's onto the reference's
  //! (FitPin), so that its correspondence and map already meet them where the fit runs.
  std::vector<std::vector<int>> landmarks;
};

struct InputRegistration {
  bool reference = false;
  Similarity to_reference;       //!< this input's shape into the reference's frame
  double orientation_deg = 0;    //!< the rotation of to_reference
  double orientation_score = 0;  //!< its residual after shape ICP (fraction of the reference's diagonal)
  double runner_up_score = 0;    //!< the best residual of an orientation not chosen (0: none tried)
  bool alike = false;            //!< alike in shape: its map was turned to the reference, and a warp tried
  bool registered = false;       //!< its map was warped (else its own map, turned, was kept)
  std::string kept_because;      //!< why a warp was not kept (empty: it was, or none was tried)
  bool untangled = false;        //!< its warped map began as its targets, untangled (else coarse to fine)
  double targets_folded = 0;     //!< share of its triangles that fold with every vertex at its target
  double distortion_ratio = 1;   //!< the warped map's distortion energy over the own map's
  //! RMS distance between its vertices, fitted onto the reference, and the reference points their map
  //! directions carry, before and after (fractions of the reference's diagonal).
  double residual_before = 0, residual = 0;
  double seconds = 0;
};

struct Registration {
  std::vector<InputRegistration> inputs;  //!< one per input
  //! The correspondence in space: each registered input's vertices placed on the reference's
  //! surface (its similarity, then the non-rigid fit where one ran); empty for the other inputs.
  std::vector<std::vector<Vec3>> placed;
};

//! Registers `maps` (each input's own bijective map, aligned to its shape; replaced in place by
//! the registered ones) and fills `reports` (the registered inputs' map reports).
//! \pre each mesh closed, manifold, one component, genus 0. \throw as sphere_map; InvalidInput for
//! landmarks that are not one list of equal length per input, or name no vertex.
[[nodiscard]] Registration register_maps(const std::vector<TriMesh>& meshes, std::vector<std::vector<Vec3>>& maps,
                                         std::vector<SphereMapReport>& reports, const RegistrationOptions& options = {},
                                         const ProgressCallback& progress = {});

//! The input every other one is registered to: the one most like the others (least summed shape-ICP
//! residual); among those within 10 % of the least, the one with the fewest vertices (a finer mesh
//! reproduces a coarser map's piecewise-linear correspondence inside its own triangles, not the other
//! way round), then the larger surface area, then the earlier input.
[[nodiscard]] int reference_input(const std::vector<TriMesh>& meshes);

}  // namespace mm
