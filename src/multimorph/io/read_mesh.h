#pragma once
//! Reading meshes: fast native readers for OBJ, PLY, OFF, STL and VRML 97; every other format
//! Assimp knows through Assimp. All polygons come back triangulated, counter-clockwise as stored.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! What a reader did besides returning the mesh (for `multimorph info` and logs).
struct ReadInfo {
  std::string format;       //!< "obj", "ply", "off", "stl", "wrl", or the extension Assimp read
  int meshes_merged = 1;    //!< meshes / shapes / solids appended into the one TriMesh
  int welded_vertices = 0;  //!< exact duplicates merged (STL, Assimp, multi-shape VRML)
  std::string encoding;     //!< "ascii", "binary", "binary_little_endian", ... where the format has several
  std::vector<std::string> notes;  //!< warnings worth a line on stderr: "merged 3 solids", "ignored header line 4"
};

//! Reads any supported mesh file; the format comes from the extension (case-insensitive), or
//! from the content when the extension is missing or unknown. NaN/Inf coordinates are kept as
//! they are (validation reports them). STL and Assimp meshes are welded (exact duplicates only).
//! \throw IoError "<path>: <problem>" (one line) when the file is missing, unreadable, empty,
//! malformed (bad numbers, truncated data, face indices out of range), has no triangles, or is in
//! a format nothing here reads.
[[nodiscard]] TriMesh read_mesh(const std::filesystem::path& path, ReadInfo* info = nullptr);

//! Reads a mesh from bytes in memory. `format` is an extension without the dot ("obj", "ply",
//! "off", "stl", "wrl", or any extension Assimp knows); empty: guessed from the content.
//! Assimp formats that reference other files (an .mtl, a glTF .bin) cannot resolve them here.
//! \throw IoError "<name_for_errors>: <problem>", as read_mesh.
[[nodiscard]] TriMesh read_mesh_from_memory(std::span<const std::byte> bytes, std::string_view format,
                                            std::string_view name_for_errors, ReadInfo* info = nullptr);

//! Lower-case extensions (no dot) read_mesh accepts, sorted.
[[nodiscard]] std::vector<std::string> readable_formats();

}  // namespace mm
