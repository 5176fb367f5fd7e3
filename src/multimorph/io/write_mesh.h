#pragma once
//! Writing meshes: OBJ, PLY, OFF, STL, glTF 2.0 (.gltf / .glb) and VRML 97, always atomically
//! (a failed write leaves the target as it was).
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct WriteOptions {
  std::string format;  //!< "obj", "ply", "off", "stl", "gltf", "glb", "wrl"; empty: from the extension
  bool ascii = false;  //!< PLY: ascii instead of binary little-endian
};

//! Writes `mesh`. Text formats and PLY keep every double exactly (shortest round-trip text,
//! binary PLY in float64); STL and glTF store float32. glTF embeds its buffer (data URI in
//! .gltf, BIN chunk in .glb).
//! \pre every triangle index in [0, #V).  \throw InvalidInput otherwise.
//! \throw IoError "<path>: <problem>" for an unknown format (the message lists the writable
//! ones), a glTF of an empty or non-finite mesh, or when the file cannot be written.
void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options = {});

//! Lower-case format names (extensions without the dot) write_mesh accepts, sorted.
[[nodiscard]] std::vector<std::string> writable_formats();

}  // namespace mm
