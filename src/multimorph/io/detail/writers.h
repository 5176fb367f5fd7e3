#pragma once
//! Internal to multimorph's io stage: writers that live in their own translation unit.
#include <filesystem>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

//! Corner normals as the writers store them: each distinct unit normal once.
struct IndexedNormals {
  std::vector<Vec3> normals;  //!< distinct unit normals
  std::vector<int> corner;    //!< 3F: normal of corner 3f+k, an index into `normals`
};

//! corner_normals(mesh, crease_angle_deg), made unit where they are not (see WriteOptions) and
//! deduplicated by value (a cube's 36 corners: 6 normals).
IndexedNormals indexed_corner_normals(const TriMesh& mesh, double crease_angle_deg);

//! glTF 2.0, one mesh, one primitive: float32 POSITION (with min/max), float32 NORMAL when
//! `normals` is given (vertices split where their corners differ), uint32 indices, one embedded
//! buffer. \throw IoError for an empty mesh or non-finite positions.
void write_gltf(const std::filesystem::path& path, const TriMesh& mesh, bool binary,
                const IndexedNormals* normals = nullptr);

}  // namespace mm::detail
