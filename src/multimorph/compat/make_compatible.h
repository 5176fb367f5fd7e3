#pragma once
//! The compat stage's one entry point: N closed genus-0 meshes -> N meshes with one connectivity and
//! vertex-to-vertex correspondence, and a report of what it cost and how close each output is to its
//! input. Each input is sphere mapped, the maps are brought into correspondence (aligned, registered,
//! landmarks met), then every input is remeshed on one grid (method A, REFERENCE §2) or the maps are
//! overlaid into a supermesh (method B, §3). The policy lives here: inputs are oriented outward,
//! names made unique, landmark points made vertices, options checked; `compat`, `view`, the demo and
//! the benchmarks all call this.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "multimorph/compat/creases.h"
#include "multimorph/compat/follow_reference.h"
#include "multimorph/compat/overlay.h"
#include "multimorph/compat/simplify.h"
#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/progress.h"
#include "multimorph/correspond/registration.h"
#include "multimorph/correspond/similarity.h"
#include "multimorph/param/sphere_map.h"

namespace mm {

//! Method A: every input remeshed on one sphere grid (compact, approximate).
struct RemeshOptions {
  GridSpec grid = parse_grid_spec("adaptive:0.003,max=50000");
  //! Put grid vertices on each input's creases, edges whose faces meet at more than this angle
  //! (snap_to_creases in creases.h); 0: off. In [0, 180).
  double crease_angle_deg = 30.0;
  //! Unfold the remeshes (repair_folds in fold_repair.h). Without it (and without creases) every output
  //! vertex is the surface point at its grid direction exactly.
  bool repair_folds = true;
  //! Where registration matched the inputs to a reference, on an adaptive grid: rounds of tangential
  //! relaxation of the reference's remesh before the others follow it (relax_remesh in
  //! follow_reference.h); 0: off.
  int relax_rounds = 3;
  //! Where a registered input's remesh stuck short of its matches, the reference's remesh moves to
  //! meet it (remesh_method; CompatInputReport::meet).
  bool meet_stuck = true;
};

//! Method B: the supermesh of all maps (exact, every sharp edge kept, larger).
struct OverlayOptions {
  OverlaySchedule schedule = OverlaySchedule::direct;  //!< both give the same supermesh (overlay.h)
  //! Compatible simplification after the exact clean-up (the default adds nothing to the clean-up,
  //! which removes only what changes no shape).
  SimplifyOptions simplify;
  //! The supermesh's size limit (overlay.h): refused before the maps are made when the inputs'
  //! sizes already say it would be exceeded (supermesh_vertices_floor), else once the crossings
  //! are counted, before it is built.
  double max_vertices = kMaxSupermeshVertices;
};

using CompatMethod = std::variant<RemeshOptions, OverlayOptions>;

//! How the maps are brought into correspondence before remeshing.
enum class AlignMode {
  //! World, then registration on the sphere (correspond/registration.h): inputs alike in shape are
  //! oriented to one reference and their maps warped to its correspondence; the others stay World.
  Auto,
  World,      //!< each map rotated to match its shape as it stands (align_to_shape, AlignFrame::World)
  Principal,  //!< each map rotated to match its shape in its principal frame (inputs in arbitrary orientations)
  None,       //!< the raw maps
};
//! "auto", "world", "principal", "none" (`compat --align`). \throw InvalidInput for another name.
[[nodiscard]] AlignMode parse_align_mode(std::string_view name);

//! A landmark: a vertex index, or a point on (or near) the surface, which the input gets as a vertex
//! (its closest surface point; the face or edge there is split).
using Landmark = std::variant<int, Vec3>;

//! The frame each output is written in (`compat --register`).
enum class OutputFrame {
  Own,         //!< each input's own coordinates
  Rigid,       //!< every output turned and moved onto the first through the correspondence (Procrustes)
  Similarity,  //!< ... and scaled
};

struct CompatOptions {
  CompatMethod method = RemeshOptions{};
  AlignMode align = AlignMode::Auto;
  //! One list per input (all the same length), or none. Each landmark becomes an output vertex that lies
  //! exactly on that landmark in every output (landmark_error says how near when a warp stalled).
  std::vector<std::vector<Landmark>> landmarks;
  OutputFrame frame = OutputFrame::Own;
  bool normalize = false;  //!< centre each output at the origin, bounding-box diagonal 1
  bool measure = true;     //!< compute the quality report (distances, normal deviation)
  //! How each input is mapped. angle_weight unset: default_angle_weight(method). `progress` and
  //! `targets` must be left empty (progress goes to CompatOptions::progress; registration sets targets).
  SphereMapOptions sphere_map;
  //! How registration runs (AlignMode::Auto); its sphere_map is replaced by the one above.
  RegistrationOptions registration;
  ProgressCallback progress;
};

struct CompatInputReport {
  std::string name;
  int input_vertices = 0, input_faces = 0;
  bool reoriented = false;    //!< its faces pointed inward and were flipped
  int landmark_vertices = 0;  //!< vertices added where landmark points fell inside faces or on edges
  SphereMapReport sphere_map;
  InputRegistration registration;  //!< registration on the sphere (AlignMode::Auto)
  double landmark_error_deg = 0;   //!< largest landmark miss of its map (radians as degrees; 0: every one met)
  double landmark_distortion = 1;  //!< the landmark warp's largest distortion of a map triangle (LandmarkWarp)
  //! Largest distance between a landmark's output vertex and the landmark on the input, as a fraction
  //! of the input's bounding-box diagonal (0: exact).
  double landmark_error = 0;
  //! The output's rigid or similarity fit onto the first output through the correspondence: what
  //! OutputFrame::Rigid/Similarity applies, and what a warning is given for when it is large.
  Similarity to_first;
  double hausdorff = 0, rms = 0;  //!< output vs input, fraction of the input's bounding-box diagonal
  double max_normal_deviation_deg = 0, mean_normal_deviation_deg = 0;
  //! Output faces turned more than 90 degrees from the surface under their centre (kFoldCosine), and
  //! their share of the output's area, after the fold repair.
  int folded_faces = 0;
  double folded_area_fraction = 0;
  FollowReport follow;  //!< method A, a registered input: its vertices moved onto the reference's matches
  //! method A, the reference: its vertices moved onto the points where a registered input stuck
  FollowReport meet;
  int folded_before_repair = 0;  //!< method A: folded faces before the repair (0 when not repaired)
  int repair_moves = 0;          //!< method A: vertex moves the repair made
  CreaseSnapReport creases;      //!< method A: the vertices put on creases
  std::vector<std::pair<std::string, double>> stage_seconds;
};

struct CompatReport {
  std::string method = "remesh";    //!< "remesh" or "overlay"
  std::string grid;                 //!< the grid name ("overlay" for method B)
  std::string schedule;             //!< method B: "direct" or "pairwise"
  std::vector<OverlayPass> passes;  //!< method B: the schedule's passes
  int degenerate_tests = 0;         //!< method B: sign tests resolved by the symbolic perturbation
  SimplifyReport cleanup;           //!< method B: the exact clean-up (what changes no shape)
  SimplifyReport simplify;          //!< method B: the requested simplification (after the clean-up)
  double angle_weight = 0;          //!< the maps' α
  int vertices = 0, faces = 0;
  bool grid_reached_tolerance = true;  //!< adaptive grids: every input within EPS
  int grid_fold_rounds = 0;            //!< adaptive grids: refinement passes for folds the repair left
  double grid_worst_error = 0;         //!< adaptive grids: estimated worst deviation (fraction of diagonal)
  //! Inputs whose correspondence implies a turn of more than 45° or a size ratio above 3 against the
  //! first, while the outputs keep their own frames (OutputFrame::Own): blends of them pass through
  //! collapsed shapes, which OutputFrame::Rigid or Similarity avoids.
  std::vector<std::string> frame_warnings;
  //! When the inputs' bounding-box diagonals differ more than kSizeRatioWarning times and the outputs
  //! keep their sizes (no normalize, no OutputFrame::Similarity): the smallest and the largest. A blend
  //! or a contact sheet is then dominated by the largest. Empty otherwise.
  std::string size_warning;
  //! Landmarks that needed an extreme warp of an input's map (distortion above kLandmarkDistortionWarning:
  //! are they the corresponding points?) or could not be met exactly.
  std::vector<std::string> landmark_warnings;
  std::vector<int> landmark_outputs;  //!< the output vertex of each landmark
  std::vector<CompatInputReport> inputs;
  std::vector<std::pair<std::string, double>> stage_seconds;
};

//! A landmark warp that distorts a map triangle's shape more than this many times is reported.
inline constexpr double kLandmarkDistortionWarning = 10;

struct CompatResult {
  CompatibleSet set;
  CompatReport report;
};

//! \pre one name per mesh; each mesh closed, manifold, one component, genus 0 (an inward-facing
//! one is flipped). One mesh is allowed: its remesh on the grid (method A) or itself (method B).
//! Names are made unique (unique_names). \throw TopologyError "<name>: <why>" for an unsuitable
//! mesh; InvalidInput for bad options or landmarks (a count that differs between inputs, an index
//! out of range, two landmarks at one point); SolverError when a map fails.
[[nodiscard]] CompatResult make_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                           const CompatOptions& options = {});

//! The maps' angle weight when CompatOptions::sphere_map.angle_weight is unset. A uniform grid
//! samples the sphere evenly, so its maps need equal areas: kDefaultAngleWeight (0.1). An adaptive
//! grid puts vertices where they are needed and the supermesh takes every vertex, so there the maps
//! keep angles: 10. Measured on 22 shapes (README): 5-15x fewer folded remesh faces, a third fewer
//! grid vertices for the same tolerance, and half the supermesh of camel, fandisk and man.
[[nodiscard]] double default_angle_weight(const CompatMethod& method);

}  // namespace mm
