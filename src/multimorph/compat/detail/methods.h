#pragma once
//! The stages of make_compatible (not installed API): the inputs' maps, method A, method B and the
//! quality report. Each works on inputs make_compatible has already checked, oriented and named.
#include <mutex>
#include <string>
#include <vector>

#include "multimorph/compat/adaptive_grid.h"
#include "multimorph/compat/fold_repair.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/compat/remesh.h"

namespace mm::detail {

//! The inputs are processed in parallel; a ProgressCallback must never be called concurrently.
class SerializedProgress {
 public:
  explicit SerializedProgress(const ProgressCallback& callback) : callback_(callback) {}
  [[nodiscard]] ProgressCallback prefixed(std::string prefix) {
    if (!callback_) return {};
    return [this, prefix = std::move(prefix)](std::string_view stage, double fraction) {
      const std::lock_guard lock(mutex_);
      callback_(prefix + std::string(stage), fraction);
    };
  }

 private:
  const ProgressCallback& callback_;
  std::mutex mutex_;
};

//! Stage 1 (input_maps.cpp): every input's sphere map with angle weight `angle_weight`, aligned as
//! options.align says (in parallel), registered on the sphere (AlignMode::Auto), then fitted to the
//! landmarks (vertex indices, one list per input or none). Fills report.inputs' sizes, map reports,
//! registration, landmark errors and times.
struct InputMaps {
  std::vector<std::vector<Vec3>> maps;    //!< one bijective map per input
  std::vector<Vec3> landmark_directions;  //!< the landmarks' common directions (empty: none)
  int reference = -1;                     //!< the input registration matched the others to (-1: none ran)
  //! Registration's correspondence in space: each registered input's vertices placed on the
  //! reference's surface (Registration::placed); empty for the others.
  std::vector<std::vector<Vec3>> placed;
};
[[nodiscard]] InputMaps input_maps(const std::vector<TriMesh>& meshes, const std::vector<std::vector<int>>& landmarks,
                                   const CompatOptions& options, double angle_weight, CompatReport& report);

//! Method A (remesh_method.cpp): the common grid (adaptive or uniform) with a vertex at each of the
//! landmark directions (place_grid_vertices; report.landmark_outputs), then every input remeshed on
//! it (remesh_input, those vertices pinned), the reference's remesh relaxed on its surface
//! (relax_remesh), the registered inputs' vertices moved onto the surface points registration
//! matched to the reference's (follow_reference), the reference's remesh moved to meet them where
//! they stuck (RemeshOptions::meet_stuck), and every output measured.
[[nodiscard]] CompatibleSet remesh_method(const std::vector<TriMesh>& meshes, const InputMaps& maps,
                                          const RemeshOptions& method, const CompatOptions& options,
                                          CompatReport& report);

//! Step 3 of method A for one input, `surface` (with `locator` on its map): the surface points at the
//! grid's directions, then, as `method` says, vertices put on the input's creases (snap_to_creases)
//! and folds repaired (repair_folds), each moving this input's copy of the directions. Those moves may
//! take faces as far from the surface as `tolerance` (the adaptive grid's epsilon, a fraction of the
//! input's diagonal; 0 for a uniform grid), or keep them as close as they were; `pinned` vertices
//! (the landmarks; empty: none) never move. Fills r's crease and fold figures and stage times.
struct InputRemesh {
  std::vector<Vec3> positions;   //!< the remesh's vertices
  std::vector<Vec3> directions;  //!< where on the input's map each one is
  std::vector<char> on_crease;   //!< per vertex, whether it was put on a crease (empty: none were)
};
[[nodiscard]] InputRemesh remesh_input(const MappedSurface& surface, const SphereLocator& locator,
                                       const SphereGrid& grid, const RemeshOptions& method, double tolerance,
                                       const std::vector<char>& pinned, CompatInputReport& r);

//! Method B (overlay_method.cpp): the supermesh of all maps (overlay.h), cleaned up exactly
//! (collapses that change no shape), simplified if asked, measured. The landmarks, at one direction
//! in every map, are supermesh vertices: report.landmark_outputs names the one at each of
//! maps.landmark_directions.
[[nodiscard]] CompatibleSet overlay_method(const std::vector<TriMesh>& meshes, const InputMaps& maps,
                                           const OverlayOptions& method, const CompatOptions& options,
                                           CompatReport& report);

//! The quality report of one output (output_quality.cpp): Metro-style Hausdorff and RMS distance to
//! its input, and the angle between each output face and the input surface under its centre, with
//! the folded faces' count and share of the area. `directions`: the output's vertices on the input's map.
void measure_output(const TriMesh& input, const SphereLocator& locator, const TriMesh& output,
                    const std::vector<Vec3>& directions, CompatInputReport& r);

}  // namespace mm::detail
