#pragma once
//! Baking what glTF cannot play into what it can: glTF moves each vertex along straight lines
//! between morph weights, so a rigid animation (rigid_blend.h) or a smooth in-between path
//! (blend.h's InbetweenPath::smooth) is sampled at times along each key interval and played as a
//! cross-fade of consecutive samples — at time t between samples j and j + 1, weight 1 − s on
//! sample j and s on sample j + 1 (s the fraction of the piece), all others 0 — a piecewise-linear
//! path in time that is exact at the samples.
//!
//! The samples: every key, then either K evenly spaced times per key interval or, by default,
//! adaptively: the piece whose cross-fade is farthest from the true shape at its quarter, half and
//! three-quarter times is halved first, until every piece is within the tolerance (or the cap is
//! hit, and the report says so). Then every piece is checked at 7 more times (its eighths) and the
//! report gives the largest vertex distance found between the baked and the true path.
//!
//! What glTF holds: a rigid bake writes each sample as a morph target of its own (the base's
//! geometry as the mesh) with those cross-fade weights; a linear blend with a smooth path is linear
//! in its weights, so cross-fading its samples is interpolating their weight vectors, and its
//! targets stay the set's own objects with one weight key per sample (the same path, fewer bytes).
#include <cstddef>
#include <optional>

#include "multimorph/anim/keyframes.h"
#include "multimorph/anim/weight_track.h"
#include "multimorph/core/compatible_set.h"

namespace mm {

struct BakeOptions {
  //! 0: choose the samples adaptively (within `tolerance`); K ≥ 1: K evenly spaced samples per key
  //! interval, its end included (K = 1: the keys alone, straight lines between the key shapes).
  int samples_per_interval = 0;
  //! Adaptive: the largest vertex distance allowed between the baked and the true path, a
  //! fraction of the base's bounding-box diagonal (0.1 %).
  double tolerance = 1e-3;
  //! Samples in all at most, keys included: the adaptive choice stops there (report.capped); K
  //! samples per interval beyond it are refused. Each sample is a full shape in memory.
  std::size_t max_samples = 1024;
};

//! How a bake came out. Distances are fractions of the base's bounding-box diagonal.
struct BakeReport {
  std::size_t samples = 0;     //!< sample times, the keys included
  bool adaptive = true;        //!< chosen within the tolerance, or K per interval
  bool capped = false;         //!< the adaptive choice stopped at max_samples before the tolerance was met
  double tolerance = 0.0;      //!< the tolerance asked for (adaptive)
  double distance = 0.0;       //!< the largest vertex distance the check found, baked vs true path
  double distance_time = 0.0;  //!< the time it was found at (s)
  std::size_t checked = 0;     //!< times checked between samples
  double diagonal = 0.0;       //!< the base's bounding-box diagonal (in the set's units)
};

//! What an animated glTF of an animation holds.
struct GltfAnimation {
  //! The objects glTF morphs between when they are not the input set's own: a rigid bake's base
  //! (object 0) and one object per sample ("rigid_0000", ...). Empty: the input set.
  std::optional<CompatibleSet> set;
  WeightTrack track;               //!< the morph-weight track over those objects (io/anim_gltf.h writes both)
  std::optional<BakeReport> bake;  //!< empty when the track is exact (weight_track)
};

struct GltfAnimationOptions {
  double fps = 30.0;  //!< weight_track's resampling rate (average mode); a bake does not use it
  BakeOptions bake;
};

//! Whether glTF cannot play `animation` as it is: the rigid method, or a smooth in-between path
//! (with in-betweens) between keys that are not steps. A step animation with the rigid method holds
//! each key's rigid shape: it is baked at its keys (exactly).
[[nodiscard]] bool needs_bake(const Animation& animation);

//! The animated glTF of `animation` on `set`: weight_track's exact track where glTF plays it,
//! otherwise the bake (see the file comment).
//! \throw InvalidInput as weight_track and PreparedBlend; for bake options out of range (K < 0, a
//! tolerance that is not positive and finite, max_samples < 2), K given for an animation that needs
//! no bake or has step keys, K per interval beyond max_samples, samples that coincide in float32;
//! SolverError as RigidBlender.
[[nodiscard]] GltfAnimation gltf_animation(const CompatibleSet& set, const Animation& animation,
                                           const GltfAnimationOptions& options = {});

}  // namespace mm
