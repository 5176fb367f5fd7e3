#pragma once
//! N closed genus-0 meshes -> N meshes with one connectivity, by either method: sphere map each
//! input, align the maps, then remesh every input on a common grid (method A, REFERENCE §2) or
//! overlay the maps into a supermesh (method B, §3); measure how far each output is from its input.
#include <string>
#include <utility>
#include <vector>

#include "multimorph/compat/overlay.h"
#include "multimorph/compat/simplify.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/progress.h"
#include "multimorph/param/sphere_map.h"

namespace mm {

enum class AlignMode {
  Auto,       //!< each map rotated to match its shape as it stands (align_to_shape, AlignFrame::World)
  Principal,  //!< each map rotated to match its shape in the shape's principal frame (inputs in arbitrary orientations)
  None,  //!< the raw maps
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
  //! Remesh faces turned more than 90 degrees from the surface under their centre, and their share
  //! of the remesh's area. Where a map is anisotropic (thin stems, tubes) a grid triangle can span
  //! several input faces across the thin direction; its remesh is a sliver whose normal is
  //! meaningless. Their count grows with the grid, their area shrinks: refining does not remove them.
  int folded_faces = 0;
  double folded_area_fraction = 0;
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
  int vertices = 0, faces = 0;
  bool grid_reached_tolerance = true;  //!< adaptive grids: every input within EPS
  double grid_worst_error = 0;         //!< adaptive grids: estimated worst deviation (fraction of diagonal)
  std::vector<CompatInputReport> inputs;
  std::vector<std::pair<std::string, double>> stage_seconds;
};

//! \pre >= 2 meshes, each closed, manifold, one component, genus 0; one name per mesh.
//! \throw TopologyError "<name>: <why>" for an unsuitable mesh; InvalidInput for a bad grid name
//! or landmark list; SolverError when a map fails.
[[nodiscard]] CompatibleSet remesh_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                              const CompatOptions& options = {}, CompatReport* report = nullptr);

//! Method B: the supermesh of all inputs' maps (overlay.h, options.schedule), cleaned up exactly
//! (collapses that change no shape), then simplified if asked. Reproduces every input exactly
//! (sharp edges included) at the price of size. Same preconditions and errors as remesh_compatible.
[[nodiscard]] CompatibleSet overlay_compatible(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                               const CompatOptions& options = {}, CompatReport* report = nullptr);

//! Stage 1 of both methods: every input's sphere map, aligned (options.align, options.landmarks);
//! fills report.inputs' names, sizes, map reports and times. Checks the inputs and landmarks.
[[nodiscard]] std::vector<std::vector<Vec3>> aligned_sphere_maps(const std::vector<TriMesh>& meshes,
                                                                 const std::vector<std::string>& names,
                                                                 const CompatOptions& options, CompatReport& report);

}  // namespace mm
