#pragma once
//! An animation's morph-weight track in glTF's terms: what an animated glTF's sampler holds
//! (io/anim_gltf.h writes it), computed here so that the writer needs no animation.
//!
//! The track reproduces Animation::coefficients, mapped to morph weights relative to object 0
//! (target_weights):
//! - step (any mode): STEP at the key times;
//! - relative and mean modes, and average mode when every key's weights have the same sum: the
//!   weights are affine in the animation's weights, so linear keys become LINEAR and cubic keys
//!   CUBICSPLINE with the per-second tangents of Animation::cubic_tangents mapped the same way;
//!   exact;
//! - average mode with key sums that differ (normalization makes the weights rational in time):
//!   LINEAR samples, exact at each sample. Each key interval is sampled at the frame rate, or,
//!   where the interval holds more frames than its curve needs, at the fewest evenly spaced
//!   samples (a power of two, at most kMaxSamplesPerInterval) whose straight lines stay within
//!   kResampleTolerance of the curve at their midpoints: a key an hour (or 10⁹ s) away costs
//!   what its curve needs, not its frames.
//! In-betweens (blend.h) bend each target's path at their weights: the track gets a key wherever
//! a target's coefficient crosses one of them between keys (linear: where the line does; cubic:
//! the roots of the Hermite, with different in- and out-tangents there), so the paths stay exact
//! in every mode above; glTF sees the in-between objects as plain morph targets. A rigid animation
//! and a smooth in-between path (between step keys) are curves no weight track plays: anim/bake.h
//! samples them.
#include <cstddef>
#include <span>
#include <vector>

#include "multimorph/anim/keyframes.h"

namespace mm {

//! Largest difference between a resampled track's straight lines and the weights they replace
//! that may stand in for sampling every frame (below float32's resolution of weights near 1).
inline constexpr double kResampleTolerance = 1e-7;
//! Samples of one key interval at most, whatever its length.
inline constexpr std::size_t kMaxSamplesPerInterval = std::size_t{1} << 16;

//! The morph-weight track of an animation.
struct WeightTrack {
  Interpolation interpolation = Interpolation::linear;  //!< LINEAR, STEP or CUBICSPLINE
  std::vector<double> times;                            //!< #K seconds, strictly increasing (also in float32)
  //! #K × (N−1) weights, key-major; for cubic #K × 3 × (N−1): in-tangent, value, out-tangent
  //! per key (glTF's order), tangents per second.
  std::vector<double> values;
  bool resampled = false;          //!< true when sampled (average mode with key sums that differ)
  std::size_t inbetween_keys = 0;  //!< keys added where a weight crosses an in-between
  int objects = 0;                 //!< N: the set the track animates has N objects, N − 1 morph targets
  // What the track was made from (an animated glTF records it):
  Interpolation key_interpolation = Interpolation::linear;  //!< the animation's interpolation
  BlendMode mode = BlendMode::relative;                     //!< its blend mode
  int base = 0;                                             //!< its base object
  double fps = 30.0;                                        //!< the frame rate it was resampled at

  //! #N−1 weights at the first key (the mesh's default weights).
  [[nodiscard]] std::vector<double> first_weights() const;
};

//! #N−1 morph-target weights (object j ≥ 1 relative to object 0) equivalent to relative-form
//! coefficients c (#N) around base b: g_j = c_j for j ≠ b, g_b = 1 − Σ_{i≠b} c_i.
//! \throw InvalidInput for a base out of range.
[[nodiscard]] std::vector<double> target_weights(std::span<const double> coefficients, int base);

//! The track that reproduces `animation` (see the file comment); fps is used only to resample.
//! \throw InvalidInput for fewer than two keys, fewer than 2 objects, fps not in (0, 1000], key
//! times that coincide in float32, Σw = 0 at a sample in average mode, the rigid method, a smooth
//! in-between path with linear or cubic keys.
[[nodiscard]] WeightTrack weight_track(const Animation& animation, double fps = 30.0);

}  // namespace mm
