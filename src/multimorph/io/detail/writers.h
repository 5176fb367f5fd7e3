#pragma once
//! Internal to multimorph's io stage: writers that live in their own translation unit.
#include <filesystem>

#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

//! glTF 2.0, one mesh, one primitive: float32 POSITION (with min/max), uint32 indices, one
//! embedded buffer. \throw IoError for an empty mesh or non-finite positions.
void write_gltf(const std::filesystem::path& path, const TriMesh& mesh, bool binary);

}  // namespace mm::detail
