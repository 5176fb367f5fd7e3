#pragma once
//! A compatible set from the files a user names: one set file, or meshes that already share one
//! connectivity (the outputs of `compat`, or shape keys exported one per file).
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/core/compatible_set.h"
#include "multimorph/io/read_mesh.h"

namespace mm {

//! Whether the path names a glTF file (.glb, .gltf; any case), read as a set by read_set.
[[nodiscard]] bool is_set_file(const std::filesystem::path& path);

//! One set file (read_set_glb), or mesh files whose connectivities are identical
//! (make_compatible_set), their objects named after the file stems, made unique (unique_names).
//! `notes` gets the mesh readers' notes as "FILE: note".
//! \throw IoError for a file problem; TopologyError "<file>: <why>" when the meshes are not one
//! connectivity; InvalidInput for no inputs.
[[nodiscard]] CompatibleSet read_set(const std::vector<std::filesystem::path>& inputs, const ReadOptions& options = {},
                                     std::vector<std::string>* notes = nullptr);

}  // namespace mm
