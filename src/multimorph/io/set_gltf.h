#pragma once
//! A compatible set as one glTF 2.0 binary (set.glb): the file `compat` writes and `blend` /
//! `animate` read, and that any glTF viewer shows as a mesh with morph targets.
//!
//! Layout: one scene, one node (named after object 0), one mesh with one triangle primitive.
//! The primitive's POSITION (float32, with min/max) is object 0, the base; object i ≥ 1 is morph
//! target i − 1 whose POSITION holds the deltas T_i − T_0 (computed in double, stored float32,
//! with the min/max glTF requires), as a sparse accessor when that is smaller. Indices are
//! uint32. mesh.extras.targetNames lists the names of objects 1..N−1 (the convention Blender and
//! three.js read), asset.extras.multimorph = {"version": 1, "objects": [all N names]}.
//! mesh.weights is all zeros (a viewer shows the base). Positions round-trip to float32.
#include <filesystem>
#include <string>
#include <string_view>

#include "multimorph/core/compatible_set.h"

namespace mm {

struct SetGlbOptions {
  bool sparse_targets = true;  //!< store a target sparse where that is smaller than dense
};

//! Writes `set` to `path` atomically (a failed write leaves the old file).
//! \throw InvalidInput for an empty set, shapes of different sizes or triangle indices out of
//! range; IoError "<path>: <problem>" for positions not finite in float32 or a write failure.
void write_set_glb(const std::filesystem::path& path, const CompatibleSet& set, const SetGlbOptions& options = {});
//! The bytes write_set_glb writes, in memory. \throw as write_set_glb ("encode_set_glb: <problem>").
[[nodiscard]] std::string encode_set_glb(const CompatibleSet& set, const SetGlbOptions& options = {});

//! Reads a set back from a glTF 2.0 file (binary .glb, or .gltf with embedded buffers) holding
//! one mesh with one triangle primitive: the base from POSITION, one object per morph target
//! (base + delta; dense or sparse accessors, any byte stride). Names come from
//! asset.extras.multimorph, else mesh.extras.targetNames and the node's (else the mesh's) name,
//! else "base" and "target1", "target2", ... Node transforms are ignored (the set is in mesh
//! space).
//! \throw IoError "<path>: <problem>" when the file is missing, not glTF, malformed, or holds
//! something else (no mesh, several meshes or primitives, not triangles, non-float positions, a
//! target without POSITION, an index out of range).
//! `file_bytes`, when given, gets the file's bytes (the viewer serves a set file as it is).
[[nodiscard]] CompatibleSet read_set_glb(const std::filesystem::path& path, std::string* file_bytes = nullptr);
//! read_set_glb of bytes in memory: `name_for_errors` starts each message; a .gltf's external
//! buffers are looked for in `base_dir` (empty: none can be resolved).
//! \throw IoError as read_set_glb.
[[nodiscard]] CompatibleSet decode_set_glb(std::string_view bytes, std::string_view name_for_errors,
                                           const std::string& base_dir = {});

}  // namespace mm
