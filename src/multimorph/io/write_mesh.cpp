// The writers of the text formats, PLY and STL; glTF is in gltf_writer.cpp.
#include "multimorph/io/write_mesh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/detail/writers.h"

namespace mm {
namespace {

static_assert(std::endian::native == std::endian::little, "the binary writers assume a little-endian host");

// Buffered output into an AtomicFile, with shortest round-trip numbers.
class Out {
 public:
  explicit Out(AtomicFile& file) : file_(file) { buffer_.reserve(kChunk + 256); }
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
    file_.commit();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  AtomicFile& file_;
  std::string buffer_;
};

void write_obj(AtomicFile& file, const TriMesh& mesh) {
  Out out(file);
  out << "# multimorph: " << std::to_string(mesh.num_vertices()) << " vertices, "
      << std::to_string(mesh.num_faces()) << " triangles\n";
  for (const Vec3& x : mesh.positions) {
    out << "v ";
    out.number(x.x()) << ' ';
    out.number(x.y()) << ' ';
    out.number(x.z()) << '\n';
    out.spill();
  }
  for (const Tri& t : mesh.triangles) {
    out << "f ";
    out.integer(t[0] + 1) << ' ';
    out.integer(t[1] + 1) << ' ';
    out.integer(t[2] + 1) << '\n';
    out.spill();
  }
  out.finish();
}

void write_off(AtomicFile& file, const TriMesh& mesh) {
  Out out(file);
  out << "OFF\n# multimorph\n";
  out.integer(mesh.num_vertices()) << ' ';
  out.integer(mesh.num_faces()) << " 0\n";
  for (const Vec3& x : mesh.positions) {
    out.number(x.x()) << ' ';
    out.number(x.y()) << ' ';
    out.number(x.z()) << '\n';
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

void write_ply(AtomicFile& file, const TriMesh& mesh, bool ascii) {
  Out out(file);
  out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\ncomment multimorph\n";
  out << "element vertex " << std::to_string(mesh.num_vertices()) << '\n';
  out << "property double x\nproperty double y\nproperty double z\n";
  out << "element face " << std::to_string(mesh.num_faces()) << '\n';
  out << "property list uchar int vertex_indices\nend_header\n";
  for (const Vec3& x : mesh.positions) {
    if (ascii) {
      out.number(x.x()) << ' ';
      out.number(x.y()) << ' ';
      out.number(x.z()) << '\n';
    } else {
      out.raw(x.x()).raw(x.y()).raw(x.z());
    }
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

void write_stl(AtomicFile& file, const TriMesh& mesh) {
  Out out(file);
  std::array<char, 80> header{};
  constexpr std::string_view kTitle = "multimorph binary STL";  // must not begin with "solid"
  std::memcpy(header.data(), kTitle.data(), kTitle.size());
  out << std::string_view(header.data(), header.size());
  out.raw(static_cast<std::uint32_t>(mesh.num_faces()));
  for (const Tri& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    Vec3 n = (b - a).cross(c - a);
    const double length = n.norm();
    n = length > 0 ? Vec3(n / length) : Vec3::Zero();
    for (const Vec3* x : std::array<const Vec3*, 4>{&n, &a, &b, &c}) {
      out.raw(static_cast<float>(x->x())).raw(static_cast<float>(x->y())).raw(static_cast<float>(x->z()));
    }
    out.raw(std::uint16_t{0});
    out.spill();
  }
  out.finish();
}

void write_wrl(AtomicFile& file, const TriMesh& mesh) {
  Out out(file);
  out << "#VRML V2.0 utf8\n# multimorph\n";
  out << "Shape {\n  geometry IndexedFaceSet {\n    coord Coordinate {\n      point [\n";
  for (const Vec3& x : mesh.positions) {
    out << "        ";
    out.number(x.x()) << ' ';
    out.number(x.y()) << ' ';
    out.number(x.z()) << ",\n";
    out.spill();
  }
  out << "      ]\n    }\n    coordIndex [\n";
  for (const Tri& t : mesh.triangles) {
    out << "      ";
    out.integer(t[0]) << ", ";
    out.integer(t[1]) << ", ";
    out.integer(t[2]) << ", -1,\n";
    out.spill();
  }
  out << "    ]\n    solid TRUE\n    ccw TRUE\n  }\n}\n";
  out.finish();
}

std::string format_list() {
  std::string list;
  for (const std::string& f : writable_formats()) list += (list.empty() ? "" : ", ") + f;
  return list;
}

}  // namespace

std::vector<std::string> writable_formats() { return {"glb", "gltf", "obj", "off", "ply", "stl", "wrl"}; }

void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options) {
  std::string format = options.format.empty() ? path.extension().string() : options.format;
  if (!format.empty() && format.front() == '.') format.erase(0, 1);
  for (char& c : format) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (format == "vrml") format = "wrl";
  const auto formats = writable_formats();
  if (std::find(formats.begin(), formats.end(), format) == formats.end()) {
    if (format.empty()) {
      throw IoError(path.string() + ": no extension to choose a format by; writable formats: " + format_list());
    }
    throw IoError(path.string() + ": cannot write '" + format + "' files; writable formats: " + format_list());
  }
  const auto nv = mesh.num_vertices();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (const int v : mesh.triangles[f]) {
      if (v < 0 || v >= nv) {
        throw InvalidInput("write_mesh " + path.string() + ": triangle " + std::to_string(f) + " references vertex " +
                           std::to_string(v) + " of " + std::to_string(nv));
      }
    }
  }
  if (format == "gltf" || format == "glb") return detail::write_gltf(path, mesh, format == "glb");
  AtomicFile file(path);
  if (format == "obj") return write_obj(file, mesh);
  if (format == "off") return write_off(file, mesh);
  if (format == "ply") return write_ply(file, mesh, options.ascii);
  if (format == "stl") return write_stl(file, mesh);
  write_wrl(file, mesh);
}

}  // namespace mm
