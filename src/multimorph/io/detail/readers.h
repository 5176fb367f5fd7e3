#pragma once
//! Internal to multimorph's io stage: the native readers and the pieces they share. Not a
//! public API (tests and benchmarks use it to force one reader).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/io/read_mesh.h"

namespace mm::detail {

//! A problem in a file's content; read_mesh turns it into IoError "<name>: <what>".
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& message);
//! Fails with "line N: <message>", N the line of `at` within [begin, at).
[[noreturn]] void fail_at(const char* begin, const char* at, const std::string& message);
//! `token` quoted for a message, cut to 32 characters, non-printable bytes escaped.
std::string quote(std::string_view token);

//! A whole file in memory (uninitialized allocation, one read).
struct FileBytes {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
  [[nodiscard]] std::string_view view() const { return {data.get(), size}; }
};
//! \throw IoError "<path>: <problem>" when missing, a directory, unreadable.
FileBytes read_file(const std::filesystem::path& path);

//! Faces as read, 0-based vertex indices not yet checked. Triangles go straight into
//! `triangles` (so that an all-triangle file needs no copy); other faces keep their corners in
//! `polygon_corners` and their place in the face order.
struct PolygonSoup {
  struct Polygon {
    std::size_t before;  //!< comes before triangles[before]
    int size;            //!< corners (may be < 3: reported as an error)
  };
  std::vector<Tri> triangles;
  std::vector<int> polygon_corners;
  std::vector<Polygon> polygons;

  void add_triangle(int a, int b, int c) { triangles.push_back({a, b, c}); }
  //! A face of any size, corner by corner: begin_face(), corner()..., end_face().
  void begin_face() { face_start_ = polygon_corners.size(); }
  void corner(int v) { polygon_corners.push_back(v); }
  //! Returns the face's corner count.
  int end_face() {
    const auto n = static_cast<int>(polygon_corners.size() - face_start_);
    if (n == 3) {
      const int* c = polygon_corners.data() + face_start_;
      triangles.push_back({c[0], c[1], c[2]});
      polygon_corners.resize(face_start_);
    } else {
      polygons.push_back({triangles.size(), n});
    }
    return n;
  }
  [[nodiscard]] std::size_t num_faces() const { return triangles.size() + polygons.size(); }

 private:
  std::size_t face_start_ = 0;
};

//! Checks every index against positions.size() and appends the triangles of each face to
//! `out` in face order, offset by `offset` (moved, not copied, when it can be). Polygons are cut
//! by ear clipping on their best-fit plane (a fan above 64 corners or when degenerate).
//! `index_base` is how the file numbers vertices (1 for OBJ), used only in the message.
//! \throw FormatError "face 3 references vertex 99 of 8", "face 2 has 2 vertices".
void append_faces(PolygonSoup&& soup, std::span<const Vec3> positions, int index_base, int offset,
                  std::vector<Tri>& out);

//! Triangulates one polygon whose indices are valid into `out` (indices as given).
void triangulate_polygon(std::span<const int> polygon, std::span<const Vec3> positions, std::vector<Tri>& out);

//! Text with a UTF-8 BOM dropped, or UTF-16 (with BOM) narrowed into `storage` (non-ASCII
//! characters become '?': every token a mesh format needs is ASCII).
std::string_view decode_text(std::string_view bytes, std::string& storage);

// The native readers. Each throws FormatError on bad content and fills `info` (format, notes).
TriMesh read_obj(std::string_view bytes, ReadInfo& info);
TriMesh read_ply(std::string_view bytes, ReadInfo& info);
TriMesh read_off(std::string_view bytes, ReadInfo& info);
TriMesh read_stl(std::string_view bytes, ReadInfo& info);
TriMesh read_wrl(std::string_view bytes, ReadInfo& info);
TriMesh read_ase(std::string_view bytes, ReadInfo& info);

//! Assimp, in this process: all meshes of the scene, transformed into world space, merged,
//! welded (exact). read_mesh runs these through import_in_child.
TriMesh read_assimp_file(const std::filesystem::path& path, ReadInfo& info);
TriMesh read_assimp_memory(std::span<const std::byte> bytes, std::string_view hint, ReadInfo& info);
//! Lower-case extensions Assimp 5 can import.
std::vector<std::string> assimp_extensions();

//! What one import in a child process may use.
struct ImporterBudget {
  std::uint64_t memory_bytes = 0;  //!< memory beyond what the child inherits from its parent
  double seconds = 0;              //!< wall-clock time, start to answer
};

//! Runs `import` in a forked child process that sends back the mesh and its info through a pipe
//! and _exits (no exit handlers; the child must not use threads). The parent reads while it
//! waits, and never hangs: it kills the child past the budget's time or memory (RLIMIT_AS in
//! the child, and the parent polling its resident memory, which alone bounds sanitizer builds).
//! \throw FormatError "the importer crashed on it (signal 11: SIGSEGV)", "the importer needed
//! more than 1 GB", "the importer took more than 30 s", "the importer's answer was malformed", or
//! the message of what `import` threw.
TriMesh import_in_child(const std::function<TriMesh(ReadInfo&)>& import, const ImporterBudget& budget, ReadInfo& info);

//! The bytes an import of `path` reads: the file's size, and for a .gltf (`ext`) also that of the
//! buffer files it names (a small .gltf may come with a large .bin).
std::uint64_t import_input_bytes(const std::filesystem::path& path, std::string_view ext);

//! The budget for an import of `input_bytes` (options' values, or the defaults of read_mesh.h).
ImporterBudget importer_budget(const ReadOptions& options, std::uint64_t input_bytes);

//! read_mesh through Assimp (in its child process) even for formats a native reader handles
//! (benchmarks, tests). \throw IoError as read_mesh.
TriMesh read_mesh_with_assimp(const std::filesystem::path& path, ReadInfo* info = nullptr,
                              const ReadOptions& options = {});

}  // namespace mm::detail
