#pragma once
//! N closed genus-0 meshes -> N meshes with one connectivity, by either method: sphere map each
//! input, align the maps, then remesh every input on a common grid (method A, REFERENCE §2) or
//! overlay the maps into a supermesh (method B, §3); measure how far each output is from its input.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "multimorph/compat/creases.h"
#include "multimorph/compat/overlay.h"
#include "multimorph/compat/remesh.h"
#include "multimorph/compat/simplify.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/progress.h"
#include "multimorph/correspond/registration.h"
#include "multimorph/param/sphere_map.h"

namespace mm {

enum class AlignMode {
  //! World, then registration on the sphere (correspond/registration.h): inputs alike in shape are
  //! oriented to one reference and their maps warped to its correspondence; the others stay World.
  Auto,
  World,      //!< each map rotated to match its shape as it stands (align_to_shape, AlignFrame::World)
  Principal,  //!< each map rotated to match its shape in the shape's principal frame (inputs in arbitrary orientations)
  None,       //!< the raw maps
};

struct CompatOptions {
  //! Method A's grid; method B (overlay_compatible) ignores it.
  std::string grid = "adaptive:0.003,max=50000";  //!< a grid name (sphere_grid.h)
  AlignMode align = AlignMode::Auto;
  //! Optional landmarks: one list of vertex indices per input (all the same length), or empty.
  std::vector<std::vector<int>> landmarks;
  //! Method B: how the maps are merged (overlay.h; both give the same supermesh).
  OverlaySchedule schedule = OverlaySchedule::direct;
  //! Method B: compatible simplification of the supermesh after its exact clean-up (the default
  //! adds nothing to that clean-up, which removes only what changes no shape).
  SimplifyOptions simplify;
  //! The maps' angle weight α (SphereMapOptions::angle_weight; it replaces sphere_map.angle_weight).
  //! Unset: default_angle_weight of the grid and method.
  std::optional<double> angle_weight;
  //! Method A: put grid vertices on each input's creases, edges whose faces meet at more than this
  //! angle (snap_to_creases in creases.h); 0: off.
  double crease_angle_deg = 30.0;
  //! Method A: unfold the remeshes (repair_folds in remesh.h). Without it (and without creases)
  //! every output vertex is the surface point at its grid direction exactly.
  bool repair_folds = true;
  bool normalize = false;     //!< centre each output at the origin, bounding-box diagonal 1
  bool measure = true;        //!< compute the quality report (distances, normal deviation)
  SphereMapOptions sphere_map;
  ProgressCallback progress;
};

struct CompatInputReport {
  std::string name;
  int input_vertices = 0, input_faces = 0;
  SphereMapReport sphere_map;
  double landmark_error_deg = 0;  //!< largest landmark miss after alignment (0 without landmarks)
  double hausdorff = 0, rms = 0;  //!< remesh vs input, fraction of the input's bounding-box diagonal
  double max_normal_deviation_deg = 0, mean_normal_deviation_deg = 0;
  //! Remesh faces turned more than 90 degrees from the surface under their centre (kFoldCosine), and
  //! their share of the remesh's area, after the fold repair.
  int folded_faces = 0;
  double folded_area_fraction = 0;
  int folded_before_repair = 0;  //!< method A: folded faces before the repair (0 when not repaired)
  int repair_moves = 0;          //!< method A: vertex moves the repair made
  CreaseSnapReport creases;      //!< method A: the vertices put on creases
  InputRegistration registration;  //!< registration on the sphere
  std::vector<std::pair<std::string, double>> stage_seconds;
};

struct CompatReport {
  std::string method = "remesh";  //!< "remesh" or "overlay"
  std::string grid;               //!< the grid name ("overlay" for method B)
  std::string schedule;             //!< method B: "direct" or "pairwise"
  std::vector<OverlayPass> passes; //!< method B: the schedule's passes
  int degenerate_tests = 0;        //!< method B: sign tests resolved by the symbolic perturbation
  SimplifyReport cleanup;          //!< method B: the exact clean-up (what changes no shape)
  SimplifyReport simplify;         //!< method B: the requested simplification (after the clean-up)
  double angle_weight = 0;         //!< the maps' α
  int vertices = 0, faces = 0;
  bool grid_reached_tolerance = true;  //!< adaptive grids: every input within EPS
  int grid_fold_rounds = 0;            //!< adaptive grids: refinement passes for folds the repair left
  double grid_worst_error = 0;         //!< adaptive grids: estimated worst deviation (fraction of diagonal)
  std::vector<CompatInputReport> inputs;
  std::vector<std::pair<std::string, double>> stage_seconds;
};

//! \pre >= 2 meshes, each closed, manifold, one component, genus 0; one name per mesh.
//! \throw TopologyError "<name>: <why>" for an unsuitable mesh; InvalidInput for a bad grid name
//! or landmark list; SolverError when a map fails.
[[nodiscard]] CompatibleSet remesh_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                              const CompatOptions& options = {}, CompatReport* report = nullptr);

//! Step 3 of method A for one input, `surface` (with `locator` on its map): the surface points at the
//! grid's directions, then, as `options` say, vertices put on the input's creases (snap_to_creases)
//! and folds repaired (repair_folds), each moving this input's copy of the directions. Those moves may
//! take faces as far from the surface as `tolerance` (the adaptive grid's epsilon, a fraction of the
//! input's diagonal; 0 for a uniform grid), or keep them as close as they were. Fills r's crease and
//! fold figures and stage times.
struct InputRemesh {
  std::vector<Vec3> positions;   //!< the remesh's vertices
  std::vector<Vec3> directions;  //!< where on the input's map each one is
};
[[nodiscard]] InputRemesh remesh_input(const MappedSurface& surface, const SphereLocator& locator, const SphereGrid& grid,
                                       const CompatOptions& options, double tolerance, CompatInputReport& r);

//! Method B: the supermesh of all inputs' maps (overlay.h, options.schedule), cleaned up exactly
//! (collapses that change no shape), then simplified if asked. Reproduces every input exactly
//! (sharp edges included) at the price of size. Same preconditions and errors as remesh_compatible.
[[nodiscard]] CompatibleSet overlay_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                               const CompatOptions& options = {}, CompatReport* report = nullptr);

//! The maps' angle weight when CompatOptions::angle_weight is unset. A uniform grid samples the sphere
//! evenly, so its maps need equal areas: SphereMapOptions' 0.1. An adaptive grid puts vertices where
//! they are needed and the supermesh (method B) takes every vertex, so there the maps keep angles: 10.
//! Measured on 22 shapes (README): 5-15x fewer folded remesh faces, a third fewer grid vertices for the
//! same tolerance, and half the supermesh of camel, fandisk and man.
[[nodiscard]] double default_angle_weight(const GridSpec& grid, bool overlay);

//! Stage 1 of both methods: every input's sphere map with angle weight `angle_weight`, aligned
//! (options.align, options.landmarks); fills report.inputs' names, sizes, map reports and times.
//! Checks the inputs and landmarks.
[[nodiscard]] std::vector<std::vector<Vec3>> aligned_sphere_maps(const std::vector<TriMesh>& meshes,
                                                                 const std::vector<std::string>& names,
                                                                 const CompatOptions& options, double angle_weight,
                                                                 CompatReport& report);

}  // namespace mm
