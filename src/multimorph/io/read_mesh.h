#pragma once
//! Reading meshes: fast native readers for OBJ, PLY, OFF, STL, VRML 97 and ASE; every other
//! format Assimp knows through Assimp, in a child process with a memory and time budget (a crash
//! or a runaway import is an IoError, never the caller's crash). All polygons come back
//! triangulated, counter-clockwise as stored.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! What a reader did besides returning the mesh (for `multimorph info` and logs).
struct ReadInfo {
  std::string format;              //!< "obj", "ply", "off", "stl", "wrl", "ase", or the extension Assimp read
  int meshes_merged = 1;           //!< meshes / shapes / solids appended into the one TriMesh
  int welded_vertices = 0;         //!< exact duplicates merged (STL, ASE, Assimp, multi-shape VRML)
  std::string encoding;            //!< "ascii", "binary", "binary_little_endian", ... where the format has several
  std::vector<std::string> notes;  //!< warnings worth a line on stderr: "merged 3 solids", "ignored header line 4"
};

//! Limits on an import through Assimp (the native readers need none: their memory is bounded by
//! the file's size). 0 picks the default for the input's size.
struct ReadOptions {
  //! Memory the import may use beyond what its child process inherits, in bytes.
  //! Default: default_importer_memory(input bytes).
  std::uint64_t importer_memory_bytes = 0;
  //! Wall-clock seconds the import may take. Default: default_importer_seconds(input bytes).
  double importer_seconds = 0;
  //! ≥ 0: after reading, weld vertices closer than this × the bounding-box diagonal
  //! (weld_vertices; 0: exactly coincident ones), counted in ReadInfo::welded_vertices — for
  //! triangle soups from exporters. Negative: only the welding a format does by itself (STL, ASE).
  double weld_tolerance = -1;
};

//! min(max(1 GB, 2000 x input), 8 GB) (GB = 10^9 bytes), sized for a 24 GB machine: the 270
//! valid assimp-testmodels Assimp reads need at most 129 MB (small files that generate geometry:
//! subdivision, NFF spheres) and at most 102 x their size above 300 KB; hostile files grow without
//! bound (a 75 KB Collada file to 19 GB, a 112 KB Quick3D file to 12 GB).
[[nodiscard]] std::uint64_t default_importer_memory(std::uint64_t input_bytes);
//! max(30 s, 5 s per MB of input) (MB = 10^6 bytes): the slowest of those models takes 1.1 s,
//! the slowest per byte reads at 0.9 MB/s.
[[nodiscard]] double default_importer_seconds(std::uint64_t input_bytes);

//! Reads any supported mesh file; the format comes from the extension (case-insensitive), or
//! from the content when the extension is missing or unknown. NaN/Inf coordinates are kept as
//! they are (validation reports them). STL, ASE and Assimp meshes are welded (exact duplicates
//! only). Assimp runs in a forked child process (see `options`); the input's size for its
//! budget is the file's, and for a .gltf also that of the buffers it names.
//! \throw IoError "<path>: <problem>" (one line) when the file is missing, unreadable, empty,
//! malformed (bad numbers, truncated data, face indices out of range), has no triangles, or is in
//! a format nothing here reads; "<path>: the importer crashed on it (signal 11: SIGSEGV)", "...
//! needed more than 1 GB", "... took more than 30 s" when Assimp crashes or exceeds its budget.
[[nodiscard]] TriMesh read_mesh(const std::filesystem::path& path, ReadInfo* info = nullptr,
                                const ReadOptions& options = {});

//! Reads a mesh from bytes in memory. `format` is an extension without the dot ("obj", "ply",
//! "off", "stl", "wrl", "ase", or any extension Assimp knows); empty: guessed from the content.
//! Assimp formats that reference other files (an .mtl, a glTF .bin) cannot resolve them here.
//! Assimp runs in a child process as for read_mesh, its budget sized by `bytes`.
//! \throw IoError "<name_for_errors>: <problem>", as read_mesh.
[[nodiscard]] TriMesh read_mesh_from_memory(std::span<const std::byte> bytes, std::string_view format,
                                            std::string_view name_for_errors, ReadInfo* info = nullptr,
                                            const ReadOptions& options = {});

//! Lower-case extensions (no dot) read_mesh accepts, sorted.
[[nodiscard]] std::vector<std::string> readable_formats();

}  // namespace mm
