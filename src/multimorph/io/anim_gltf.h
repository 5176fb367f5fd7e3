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
//! The sampler is a WeightTrack (anim/weight_track.h: exact, or resampled in average mode where
//! the weights are rational in time), written as it is; asset extras record how it was made.
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/anim/weight_track.h"
#include "multimorph/core/compatible_set.h"

namespace mm {

struct AnimationGlbOptions {
  bool sparse_targets = true;  //!< sparse accessors where smaller
  bool normals = true;         //!< NORMAL on the base and NORMAL deltas on the targets
  std::string name = "morph";  //!< the animation's name
};

//! Writes the set animated by `track` (weight_track of an animation of it) atomically.
//! \throw InvalidInput for a track of another object count or malformed, an empty set or
//! triangle indices out of range; IoError "<path>: <problem>" for positions not finite in float32,
//! a file over 4 GiB or a write failure.
void write_animation_glb(const std::filesystem::path& path, const CompatibleSet& set, const WeightTrack& track,
                         const AnimationGlbOptions& options = {});
//! The bytes write_animation_glb writes, in memory. \throw as write_animation_glb
//! ("encode_animation_glb: <problem>").
[[nodiscard]] std::string encode_animation_glb(const CompatibleSet& set, const WeightTrack& track,
                                               const AnimationGlbOptions& options = {});

}  // namespace mm
