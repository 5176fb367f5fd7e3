#pragma once
//! An animated compatible set as one glTF 2.0 binary (anim.glb): what `multimorph animate`
//! writes for Blender, three.js and other glTF clients.
//!
//! Layout: as set_gltf.h (one scene, node, mesh, triangle primitive; object 0 is the base,
//! objects 1..N−1 are morph targets; mesh.extras.targetNames; asset.extras.multimorph), plus a
//! unit NORMAL (angle-weighted vertex normals) on the base and NORMAL deltas on every target,
//! each target accessor sparse where that is smaller, and one animation with one channel on the
//! node's `weights`. read_set_glb reads the file back as a set.
//!
//! The sampler reproduces Animation::coefficients exactly (up to float32), mapped to morph
//! weights relative to object 0 (target_weights):
//! - step (any mode): STEP at the key times;
//! - relative and mean modes, and average mode when every key's weights have the same sum: the
//!   weights are affine in the animation's weights, so linear keys become LINEAR and cubic keys
//!   CUBICSPLINE with the per-second tangents of Animation::cubic_tangents mapped the same way;
//! - average mode with key sums that differ (normalization makes the weights rational in time):
//!   resampled at the frame rate (plus every key time) with LINEAR, exact at those samples.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "multimorph/anim/keyframes.h"
#include "multimorph/core/compatible_set.h"

namespace mm {

//! The morph-weight track of an animation in glTF's terms.
struct WeightTrack {
  Interpolation interpolation = Interpolation::linear;  //!< LINEAR, STEP or CUBICSPLINE
  std::vector<double> times;   //!< #K seconds, strictly increasing (also in float32)
  //! #K × (N−1) weights, key-major; for cubic #K × 3 × (N−1): in-tangent, value, out-tangent
  //! per key (glTF's order), tangents per second.
  std::vector<double> values;
  bool resampled = false;      //!< true when sampled at the frame rate (average mode)
};

//! #N−1 morph-target weights (object j ≥ 1 relative to object 0) equivalent to relative-form
//! coefficients c (#N) around base b: g_j = c_j for j ≠ b, g_b = 1 − Σ_{i≠b} c_i.
[[nodiscard]] std::vector<double> target_weights(std::span<const double> coefficients, int base);

//! The sampler that reproduces `animation` (see the file comment); fps is used only to resample.
//! \throw InvalidInput for fewer than two keys, fewer than 2 objects, fps not in (0, 1000], key
//! times that coincide in float32, Σw = 0 at a sample in average mode.
[[nodiscard]] WeightTrack weight_track(const Animation& animation, double fps = 30.0);

struct AnimationGlbOptions {
  double fps = 30.0;            //!< resampling rate where one is needed
  bool sparse_targets = true;   //!< sparse accessors where smaller
  bool normals = true;          //!< NORMAL on the base and NORMAL deltas on the targets
  std::string name = "morph";   //!< the animation's name
};

//! Writes the animated set atomically. \pre check_applies_to(animation, set).
//! \throw InvalidInput as weight_track, for an object count that differs from the set's, an
//! empty set or triangle indices out of range; IoError "<path>: <problem>" for positions not
//! finite in float32 or a write failure.
void write_animation_glb(const std::filesystem::path& path, const CompatibleSet& set, const Animation& animation,
                         const AnimationGlbOptions& options = {});

}  // namespace mm
