// read_mesh: picks the reader by extension (or content), runs Assimp in a child process, turns
// every failure into one IoError.
#include "multimorph/io/read_mesh.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <new>
#include <nlohmann/json.hpp>

#include "multimorph/core/errors.h"
#include "multimorph/core/weld.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm {
namespace {

enum class Native { None, Obj, Ply, Off, Stl, Wrl, Ase };

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string extension_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  return ext.empty() ? ext : lower(ext.substr(1));
}

Native native_by_name(std::string_view format) {
  if (format == "obj") return Native::Obj;
  if (format == "ply") return Native::Ply;
  if (format == "off") return Native::Off;
  if (format == "stl") return Native::Stl;
  if (format == "wrl" || format == "vrml") return Native::Wrl;
  if (format == "ase") return Native::Ase;
  return Native::None;
}

// For files without a (known) extension: the magic numbers of the native formats.
Native native_by_content(std::string_view bytes) {
  if (bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n") return Native::Ply;
  if (bytes.substr(0, 10) == "#VRML V2.0") return Native::Wrl;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little-endian hosts only
    if (n > 0 && bytes.size() == 84 + 50 * std::uint64_t{n}) return Native::Stl;
  }
  const char* end = bytes.data() + bytes.size();
  const char* p = detail::skip_spaces(bytes.data(), end);
  const std::string_view first = detail::token_at(p, end);
  if (first == "solid") return Native::Stl;
  if (first == "*3DSMAX_ASCIIEXPORT") return Native::Ase;
  if (first.size() >= 3 && first.size() <= 8 && first.substr(first.size() - 3) == "OFF") return Native::Off;
  return Native::None;
}

TriMesh read_native(Native format, std::string_view bytes, ReadInfo& info) {
  switch (format) {
    case Native::Obj:
      return detail::read_obj(bytes, info);
    case Native::Ply:
      return detail::read_ply(bytes, info);
    case Native::Off:
      return detail::read_off(bytes, info);
    case Native::Stl:
      return detail::read_stl(bytes, info);
    case Native::Wrl:
      return detail::read_wrl(bytes, info);
    case Native::Ase:
      return detail::read_ase(bytes, info);
    case Native::None:
      break;
  }
  detail::fail("no reader");
}

// Runs a reader; every failure leaves as IoError "<name>: <problem>", and an empty result too.
template <class Read>
TriMesh guarded(std::string_view name, ReadInfo* info, Read&& read) {
  ReadInfo local;
  TriMesh mesh;
  const auto error = [&](const std::string& problem) { return IoError(std::string(name) + ": " + problem); };
  try {
    mesh = read(local);
  } catch (const detail::FormatError& e) {
    throw error(e.what());
  } catch (const IoError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw error("out of memory while reading");
  } catch (const std::exception& e) {
    throw error(e.what());
  }
  if (mesh.triangles.empty()) {
    throw error(mesh.positions.empty() ? "no vertices and no triangles"
                                       : "no triangles (only " + std::to_string(mesh.num_vertices()) + " vertices)");
  }
  if (info != nullptr) *info = std::move(local);
  return mesh;
}

void require_regular_nonempty(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw IoError(path.string() + ": no such file");
  if (std::filesystem::is_directory(status)) throw IoError(path.string() + ": is a directory");
  if (std::filesystem::is_regular_file(status) && std::filesystem::file_size(path, ec) == 0 && !ec) {
    throw IoError(path.string() + ": file is empty");
  }
}

std::uint64_t file_size_or_zero(const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  return ec ? 0 : static_cast<std::uint64_t>(size);
}

// Assimp in its child process (import_in_child): its crash, memory and time are bounded.
TriMesh assimp_file(const std::filesystem::path& path, std::string_view ext, const ReadOptions& options,
                    ReadInfo& info) {
  const detail::ImporterBudget budget = detail::importer_budget(options, detail::import_input_bytes(path, ext));
  // Assimp opens the file itself so that the files it references (.mtl, .bin) resolve.
  return detail::import_in_child([&](ReadInfo& i) { return detail::read_assimp_file(path, i); }, budget, info);
}

}  // namespace

std::uint64_t default_importer_memory(std::uint64_t input_bytes) {
  constexpr std::uint64_t kFloor = 1'000'000'000, kCap = 8'000'000'000, kPerByte = 2000;
  return std::min(std::max(kFloor, input_bytes > kCap / kPerByte ? kCap : kPerByte * input_bytes), kCap);
}

double default_importer_seconds(std::uint64_t input_bytes) {
  return std::max(30.0, 5.0 * static_cast<double>(input_bytes) / 1e6);
}

namespace {

// ReadOptions::weld_tolerance applied to a mesh as read.
TriMesh welded(TriMesh mesh, ReadInfo* info, const ReadOptions& options) {
  if (options.weld_tolerance < 0) return mesh;
  const WeldResult w = weld_vertices(mesh, options.weld_tolerance);
  if (info) {
    info->welded_vertices += w.merged_vertices;
    if (w.merged_vertices > 0) info->notes.push_back("welded " + std::to_string(w.merged_vertices) + " vertices");
  }
  return mesh;
}

TriMesh read_unwelded(const std::filesystem::path& path, ReadInfo* info, const ReadOptions& options) {
  const std::string name = path.string();
  const std::string ext = extension_of(path);
  Native format = native_by_name(ext);
  const std::vector<std::string> assimp = detail::assimp_extensions();
  const bool assimp_knows = !ext.empty() && std::find(assimp.begin(), assimp.end(), ext) != assimp.end();
  if (format == Native::None && assimp_knows) {
    require_regular_nonempty(path);
    return guarded(name, info, [&](ReadInfo& i) { return assimp_file(path, ext, options, i); });
  }
  const detail::FileBytes bytes = detail::read_file(path);
  if (bytes.size == 0) throw IoError(name + ": file is empty");
  if (format == Native::None) format = native_by_content(bytes.view());
  if (format == Native::None) {
    return guarded(name, info, [&](ReadInfo& i) { return assimp_file(path, ext, options, i); });
  }
  return guarded(name, info, [&](ReadInfo& i) { return read_native(format, bytes.view(), i); });
}

}  // namespace

TriMesh read_mesh(const std::filesystem::path& path, ReadInfo* info, const ReadOptions& options) {
  ReadInfo local;
  ReadInfo& i = info ? *info : local;
  return welded(read_unwelded(path, &i, options), &i, options);
}

TriMesh read_mesh_from_memory(std::span<const std::byte> bytes, std::string_view format,
                              std::string_view name_for_errors, ReadInfo* info, const ReadOptions& options) {
  std::string fmt = lower(format);
  if (!fmt.empty() && fmt.front() == '.') fmt.erase(0, 1);
  if (bytes.empty()) throw IoError(std::string(name_for_errors) + ": file is empty");
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  Native native = native_by_name(fmt);
  if (native == Native::None && fmt.empty()) native = native_by_content(text);
  if (native != Native::None) {
    return welded(guarded(name_for_errors, info, [&](ReadInfo& i) { return read_native(native, text, i); }), info,
                  options);
  }
  const detail::ImporterBudget budget = detail::importer_budget(options, bytes.size());
  return welded(guarded(name_for_errors, info,
                        [&](ReadInfo& i) {
                          return detail::import_in_child(
                              [&](ReadInfo& c) { return detail::read_assimp_memory(bytes, fmt, c); }, budget, i);
                        }),
                info, options);
}

std::vector<std::string> readable_formats() {
  std::vector<std::string> formats = detail::assimp_extensions();
  for (const char* ext : {"obj", "ply", "off", "stl", "wrl", "vrml", "ase"}) formats.emplace_back(ext);
  std::sort(formats.begin(), formats.end());
  formats.erase(std::unique(formats.begin(), formats.end()), formats.end());
  return formats;
}

namespace detail {

std::uint64_t import_input_bytes(const std::filesystem::path& path, std::string_view ext) {
  std::uint64_t total = file_size_or_zero(path);
  if (ext != "gltf" || total > (std::uint64_t{64} << 20)) return total;
  try {  // best effort: a malformed file counts alone
    const FileBytes bytes = read_file(path);
    const nlohmann::json gltf = nlohmann::json::parse(bytes.view());
    for (const nlohmann::json& buffer : gltf.at("buffers")) {
      const std::string uri = buffer.value("uri", "");
      if (uri.empty() || uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) continue;
      total += file_size_or_zero(path.parent_path() / uri);
    }
  } catch (const std::exception&) {
  }
  return total;
}

ImporterBudget importer_budget(const ReadOptions& options, std::uint64_t input_bytes) {
  return {.memory_bytes =
              options.importer_memory_bytes > 0 ? options.importer_memory_bytes : default_importer_memory(input_bytes),
          .seconds = options.importer_seconds > 0 ? options.importer_seconds : default_importer_seconds(input_bytes)};
}

TriMesh read_mesh_with_assimp(const std::filesystem::path& path, ReadInfo* info, const ReadOptions& options) {
  require_regular_nonempty(path);
  return guarded(path.string(), info, [&](ReadInfo& i) { return assimp_file(path, extension_of(path), options, i); });
}

}  // namespace detail
}  // namespace mm
