// The writers of the text formats, PLY and STL; glTF is in gltf_writer.cpp.
#include "multimorph/io/write_mesh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <optional>
#include <unordered_map>

#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/detail/writers.h"

namespace mm {
namespace {

static_assert(std::endian::native == std::endian::little, "the binary writers assume a little-endian host");

// Buffered output into a sink, with shortest round-trip numbers.
class Out {
 public:
  explicit Out(ByteSink& file) : file_(file) { buffer_.reserve(kChunk + 256); }
  Out& operator<<(std::string_view s) {
    buffer_.append(s);
    return *this;
  }
  Out& operator<<(char c) {
    buffer_.push_back(c);
    return *this;
  }
  Out& number(double x) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    buffer_.append(tmp, r.ptr);
    return *this;
  }
  //! "x y z"
  Out& numbers(const Vec3& x) {
    number(x.x()) << ' ';
    number(x.y()) << ' ';
    return number(x.z());
  }
  Out& integer(long long x) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    buffer_.append(tmp, r.ptr);
    return *this;
  }
  template <class T>
  Out& raw(const T& value) {
    buffer_.append(reinterpret_cast<const char*>(&value), sizeof(T));
    return *this;
  }
  //! Call once per record: hands full chunks to the file.
  void spill() {
    if (buffer_.size() >= kChunk) {
      file_.write(buffer_);
      buffer_.clear();
    }
  }
  void finish() {
    file_.write(buffer_);
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  ByteSink& file_;
  std::string buffer_;
};

// core/normals.h gives unit normals, or zero / NaN where there is none.
bool has_direction(const Vec3& n) { return n.allFinite() && n.squaredNorm() > 0.5; }

// Per-vertex normals for PLY and OFF (empty when not asked for).
std::vector<Vec3> file_vertex_normals(const TriMesh& mesh, const WriteOptions& options) {
  if (!options.crease_angle_deg) return {};
  std::vector<Vec3> normals = vertex_normals(mesh);
  for (Vec3& n : normals)
    if (!has_direction(n)) n = Vec3::UnitZ();
  return normals;
}

void write_obj(ByteSink& file, const TriMesh& mesh, const detail::IndexedNormals* normals) {
  Out out(file);
  out << "# multimorph: " << std::to_string(mesh.num_vertices()) << " vertices, " << std::to_string(mesh.num_faces())
      << " triangles\n";
  for (const Vec3& x : mesh.positions) {
    out << "v ";
    out.numbers(x) << '\n';
    out.spill();
  }
  if (normals != nullptr) {
    for (const Vec3& n : normals->normals) {
      out << "vn ";
      out.numbers(n) << '\n';
      out.spill();
    }
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    out << "f";
    for (int k = 0; k < 3; ++k) {
      out << ' ';
      out.integer(mesh.triangles[f][k] + 1);
      if (normals != nullptr) {
        out << "//";
        out.integer(normals->corner[3 * f + k] + 1);
      }
    }
    out << '\n';
    out.spill();
  }
  out.finish();
}

void write_off(ByteSink& file, const TriMesh& mesh, const std::vector<Vec3>& normals) {
  Out out(file);
  out << (normals.empty() ? "OFF" : "NOFF") << "\n# multimorph\n";
  out.integer(mesh.num_vertices()) << ' ';
  out.integer(mesh.num_faces()) << " 0\n";
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    out.numbers(mesh.positions[v]);
    if (!normals.empty()) {
      out << ' ';
      out.numbers(normals[v]);
    }
    out << '\n';
    out.spill();
  }
  for (const Tri& t : mesh.triangles) {
    out << "3 ";
    out.integer(t[0]) << ' ';
    out.integer(t[1]) << ' ';
    out.integer(t[2]) << '\n';
    out.spill();
  }
  out.finish();
}

void write_ply(ByteSink& file, const TriMesh& mesh, bool ascii, const std::vector<Vec3>& normals) {
  Out out(file);
  out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\ncomment multimorph\n";
  out << "element vertex " << std::to_string(mesh.num_vertices()) << '\n';
  out << "property double x\nproperty double y\nproperty double z\n";
  if (!normals.empty()) out << "property double nx\nproperty double ny\nproperty double nz\n";
  out << "element face " << std::to_string(mesh.num_faces()) << '\n';
  out << "property list uchar int vertex_indices\nend_header\n";
  const auto vec = [&](const Vec3& x) {
    if (ascii)
      out.numbers(x);
    else
      out.raw(x.x()).raw(x.y()).raw(x.z());
  };
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    vec(mesh.positions[v]);
    if (!normals.empty()) {
      if (ascii) out << ' ';
      vec(normals[v]);
    }
    if (ascii) out << '\n';
    out.spill();
  }
  for (const Tri& t : mesh.triangles) {
    if (ascii) {
      out << "3 ";
      out.integer(t[0]) << ' ';
      out.integer(t[1]) << ' ';
      out.integer(t[2]) << '\n';
    } else {
      out.raw(std::uint8_t{3}).raw(std::int32_t{t[0]}).raw(std::int32_t{t[1]}).raw(std::int32_t{t[2]});
    }
    out.spill();
  }
  out.finish();
}

void write_stl(ByteSink& file, const TriMesh& mesh) {
  Out out(file);
  std::array<char, 80> header{};
  constexpr std::string_view kTitle = "multimorph binary STL";  // must not begin with "solid"
  std::memcpy(header.data(), kTitle.data(), kTitle.size());
  out << std::string_view(header.data(), header.size());
  out.raw(static_cast<std::uint32_t>(mesh.num_faces()));
  const std::vector<Vec3> normals = face_normals(mesh);  // zero for a degenerate face, as STL allows
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Tri& t = mesh.triangles[f];
    for (const Vec3* x : {&normals[f], &mesh.positions[t[0]], &mesh.positions[t[1]], &mesh.positions[t[2]]}) {
      out.raw(static_cast<float>(x->x())).raw(static_cast<float>(x->y())).raw(static_cast<float>(x->z()));
    }
    out.raw(std::uint16_t{0});
    out.spill();
  }
  out.finish();
}

// Points or vectors of an MFVec3f, one a line.
void write_vrml_vectors(Out& out, const std::vector<Vec3>& vectors) {
  for (const Vec3& x : vectors) {
    out << "        ";
    out.numbers(x) << ",\n";
    out.spill();
  }
}

// Three indices a face, index(f, k) for corner k of face f, each face ended by -1.
template <class Index>
void write_vrml_faces(Out& out, std::size_t faces, const Index& index) {
  for (std::size_t f = 0; f < faces; ++f) {
    out << "      ";
    out.integer(index(f, 0)) << ", ";
    out.integer(index(f, 1)) << ", ";
    out.integer(index(f, 2)) << ", -1,\n";
    out.spill();
  }
}

void write_wrl(ByteSink& file, const TriMesh& mesh, const detail::IndexedNormals* normals) {
  Out out(file);
  out << "#VRML V2.0 utf8\n# multimorph\n";
  out << "Shape {\n  geometry IndexedFaceSet {\n    coord Coordinate {\n      point [\n";
  write_vrml_vectors(out, mesh.positions);
  out << "      ]\n    }\n    coordIndex [\n";
  write_vrml_faces(out, mesh.triangles.size(), [&](std::size_t f, int k) { return mesh.triangles[f][k]; });
  out << "    ]\n";
  if (normals != nullptr) {
    out << "    normal Normal {\n      vector [\n";
    write_vrml_vectors(out, normals->normals);
    out << "      ]\n    }\n    normalIndex [\n";
    write_vrml_faces(out, mesh.triangles.size(), [&](std::size_t f, int k) { return normals->corner[3 * f + k]; });
    out << "    ]\n    normalPerVertex TRUE\n";
  }
  out << "    solid TRUE\n    ccw TRUE\n  }\n}\n";
  out.finish();
}

std::string format_list() {
  std::string list;
  for (const std::string& f : writable_formats()) list += (list.empty() ? "" : ", ") + f;
  return list;
}

}  // namespace

namespace detail {

IndexedNormals indexed_corner_normals(const TriMesh& mesh, double crease_angle_deg) {
  const CornerNormalGroups groups = corner_normal_groups(mesh, crease_angle_deg);
  std::vector<Vec3> smooth;  // computed only when a group has no normal of its own
  // Equal normals hash alike (std::hash<double> gives 0.0 and -0.0 one hash).
  const auto hash = [](const std::array<double, 3>& x) {
    const std::hash<double> h;
    return (h(x[0]) * 0x9E3779B97F4A7C15ull ^ h(x[1])) * 0x9E3779B97F4A7C15ull ^ h(x[2]);
  };
  std::unordered_map<std::array<double, 3>, int, decltype(hash)> index_of(groups.normals.size(), hash);
  std::vector<int> index_of_group(groups.normals.size(), -1);
  IndexedNormals out;
  out.corner.resize(groups.corner_group.size());
  for (std::size_t c = 0; c < out.corner.size(); ++c) {
    int& index = index_of_group[groups.corner_group[c]];
    if (index == -1) {
      Vec3 n = groups.normals[groups.corner_group[c]];
      if (!has_direction(n)) {
        if (smooth.empty()) smooth = vertex_normals(mesh);
        n = smooth[mesh.triangles[c / 3][c % 3]];
        if (!has_direction(n)) n = Vec3::UnitZ();
      }
      const auto [at, added] = index_of.try_emplace({n.x(), n.y(), n.z()}, static_cast<int>(out.normals.size()));
      if (added) out.normals.push_back(n);
      index = at->second;
    }
    out.corner[c] = index;
  }
  return out;
}

}  // namespace detail

namespace {

// \throw InvalidInput for a triangle index out of range (the writers' precondition).
void check_triangles(const std::string& name, const TriMesh& mesh) {
  const auto nv = mesh.num_vertices();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (const int v : mesh.triangles[f]) {
      if (v < 0 || v >= nv) {
        throw InvalidInput("write_mesh " + name + ": triangle " + std::to_string(f) + " references vertex " +
                           std::to_string(v) + " of " + std::to_string(nv));
      }
    }
  }
}

}  // namespace

std::vector<std::string> writable_formats() { return {"glb", "gltf", "obj", "off", "ply", "stl", "wrl"}; }

namespace {

// The format `options` or else `path`'s extension names, after checking `mesh` and `options`
// (`name`: the file or "encode_mesh", for messages).
std::string checked_format(const std::string& name, const std::filesystem::path& path, const TriMesh& mesh,
                           const WriteOptions& options) {
  std::string format = options.format.empty() ? path.extension().string() : options.format;
  if (!format.empty() && format.front() == '.') format.erase(0, 1);
  for (char& c : format) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (format == "vrml") format = "wrl";
  const auto formats = writable_formats();
  if (std::find(formats.begin(), formats.end(), format) == formats.end()) {
    if (format.empty())
      throw IoError(name + ": no format or extension to choose one by; writable formats: " + format_list());
    throw IoError(name + ": cannot write '" + format + "' files; writable formats: " + format_list());
  }
  check_triangles(name, mesh);
  if (options.crease_angle_deg && !(*options.crease_angle_deg >= 0.0 && *options.crease_angle_deg <= 180.0)) {
    throw InvalidInput("write_mesh " + name + ": crease angle " + std::to_string(*options.crease_angle_deg) +
                       " is not in [0, 180] degrees");
  }
  return format;
}

// Encodes a checked mesh in `format` into `out`; `stem` names a glTF mesh.
void encode(ByteSink& out, const std::string& name, const std::string& stem, const TriMesh& mesh,
            const std::string& format, const WriteOptions& options) {
  std::optional<detail::IndexedNormals> corner;
  if (options.crease_angle_deg && (format == "gltf" || format == "glb" || format == "obj" || format == "wrl")) {
    corner = detail::indexed_corner_normals(mesh, *options.crease_angle_deg);
  }
  const detail::IndexedNormals* normals = corner ? &*corner : nullptr;
  if (format == "gltf" || format == "glb") {
    const detail::GltfMesh entry{mesh, stem, "", normals};
    return detail::encode_gltf(out, name, std::span(&entry, 1), format == "glb");
  }
  if (format == "obj") return write_obj(out, mesh, normals);
  if (format == "off") return write_off(out, mesh, file_vertex_normals(mesh, options));
  if (format == "ply") return write_ply(out, mesh, options.ascii, file_vertex_normals(mesh, options));
  if (format == "stl") return write_stl(out, mesh);
  write_wrl(out, mesh, normals);
}

std::vector<detail::GltfMesh> glb_entries(const std::string& name, std::span<const TriMesh> meshes,
                                          std::span<const std::string> names) {
  if (meshes.empty() || names.size() != meshes.size()) {
    throw InvalidInput("write_meshes_glb " + name + ": " + std::to_string(meshes.size()) + " meshes and " +
                       std::to_string(names.size()) + " names");
  }
  std::vector<detail::GltfMesh> entries;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    check_triangles(name, meshes[i]);
    entries.push_back({meshes[i], names[i], names[i]});
  }
  return entries;
}

}  // namespace

void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options) {
  const std::string format = checked_format(path.string(), path, mesh, options);
  AtomicFile file(path);
  encode(file, path.string(), options.name.empty() ? path.stem().string() : options.name, mesh, format, options);
  file.commit();
}

std::string encode_mesh(const TriMesh& mesh, const WriteOptions& options) {
  const std::string name = "encode_mesh";
  if (options.format.empty()) throw InvalidInput(name + ": no format given; writable formats: " + format_list());
  const std::string format = checked_format(name, {}, mesh, options);
  StringSink out;
  encode(out, name, options.name.empty() ? "mesh" : options.name, mesh, format, options);
  return std::move(out).take();
}

void write_meshes_glb(const std::filesystem::path& path, std::span<const TriMesh> meshes,
                      std::span<const std::string> names) {
  const std::vector<detail::GltfMesh> entries = glb_entries(path.string(), meshes, names);
  AtomicFile file(path);
  detail::encode_gltf(file, path.string(), entries, /*binary=*/true);
  file.commit();
}

std::string encode_meshes_glb(std::span<const TriMesh> meshes, std::span<const std::string> names) {
  const std::vector<detail::GltfMesh> entries = glb_entries("encode_meshes_glb", meshes, names);
  StringSink out;
  detail::encode_gltf(out, "encode_meshes_glb", entries, /*binary=*/true);
  return std::move(out).take();
}

}  // namespace mm
