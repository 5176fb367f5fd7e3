#pragma once
//! Writing meshes: OBJ, PLY, OFF, STL, glTF 2.0 (.gltf / .glb) and VRML 97, to a file always
//! atomically (a failed write leaves the target as it was), or to bytes in memory (encode_*).
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct WriteOptions {
  std::string format;  //!< "obj", "ply", "off", "stl", "gltf", "glb", "wrl"; empty: from the extension
  bool ascii = false;  //!< PLY: ascii instead of binary little-endian
  //! Unset: positions and triangles only. Set: also normals, sharp across edges whose face
  //! normals differ by more than this many degrees ([0, 180]; core/normals.h corner_normals),
  //! smooth elsewhere, as far as the format can hold them:
  //! - OBJ: exact corner normals, `vn` lines (each distinct normal once) and `f v//n`;
  //! - glTF / GLB: a per-vertex NORMAL, so a vertex whose corners differ (on a crease) is split
  //!   into one vertex per normal; smooth vertices stay one vertex and keep their number;
  //! - VRML: exact corner normals, a Normal node with a normalIndex per corner;
  //! - PLY (`nx ny nz`) and OFF (`NOFF`): per-vertex angle-weighted normals, crease angle unused:
  //!   neither format has corner normals and splitting would break the vertex correspondence
  //!   of a compatible set;
  //! - STL: always one facet normal per triangle, with or without this option.
  //! Every normal written has unit length: where there is none (a degenerate face, an unused
  //! vertex, non-finite positions) the vertex normal stands in, else +z.
  std::optional<double> crease_angle_deg;
  std::string name;  //!< glTF: the mesh's name; empty: the file's stem (write_mesh), "mesh" (encode_mesh)
};

//! Writes `mesh`. Text formats and PLY keep every double exactly (shortest round-trip text,
//! binary PLY in float64); STL and glTF store float32. glTF embeds its buffer (data URI in
//! .gltf, BIN chunk in .glb).
//! \pre every triangle index in [0, #V); crease angle, when set, in [0, 180].
//! \throw InvalidInput otherwise.
//! \throw IoError "<path>: <problem>" for an unknown format (the message lists the writable
//! ones), a glTF of an empty or non-finite mesh, or when the file cannot be written.
void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options = {});

//! The bytes write_mesh writes, in memory; options.format names the format (required: there is
//! no extension). \throw as write_mesh ("encode_mesh: <problem>").
[[nodiscard]] std::string encode_mesh(const TriMesh& mesh, const WriteOptions& options);

//! Several meshes in one glTF binary, positions and triangles only: one mesh and one node per
//! entry, both named names[i], in order, in one scene (e.g. the inputs of a compatible set, each
//! in its own coordinates). \pre names.size() == meshes.size() ≥ 1, triangle indices in range.
//! \throw InvalidInput otherwise; IoError as write_mesh for glTF.
void write_meshes_glb(const std::filesystem::path& path, std::span<const TriMesh> meshes,
                      std::span<const std::string> names);
//! The bytes write_meshes_glb writes, in memory. \throw as write_meshes_glb.
[[nodiscard]] std::string encode_meshes_glb(std::span<const TriMesh> meshes, std::span<const std::string> names);

//! Lower-case format names (extensions without the dot) write_mesh accepts, sorted.
[[nodiscard]] std::vector<std::string> writable_formats();

}  // namespace mm
