#pragma once
//! Internal to multimorph's io stage: writers that live in their own translation unit.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/io/byte_sink.h"

namespace mm::detail {

//! Corner normals as the writers store them: each distinct unit normal once.
struct IndexedNormals {
  std::vector<Vec3> normals;  //!< distinct unit normals
  std::vector<int> corner;    //!< 3F: normal of corner 3f+k, an index into `normals`
};

//! corner_normals(mesh, crease_angle_deg), made unit where they are not (see WriteOptions) and
//! deduplicated by value (a cube's 36 corners: 6 normals).
IndexedNormals indexed_corner_normals(const TriMesh& mesh, double crease_angle_deg);

//! One mesh of a glTF file, with the names its mesh and node get (an empty name is left out).
struct GltfMesh {
  const TriMesh& mesh;
  std::string mesh_name;
  std::string node_name;
  const IndexedNormals* normals = nullptr;
};

//! glTF 2.0 with one mesh (one primitive) and one node per entry, in order, all in one scene:
//! float32 POSITION (with min/max), float32 NORMAL when the entry has normals (vertices split
//! where their corners differ), uint32 indices, one embedded buffer.
//! Encoded into `out`. \throw IoError "<name>: <problem>" for an empty mesh or non-finite positions.
void encode_gltf(ByteSink& out, const std::string& name, std::span<const GltfMesh> meshes, bool binary);

}  // namespace mm::detail
