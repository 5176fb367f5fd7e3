// Shared by the native readers: errors, whole-file reading, text decoding, face checking.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "multimorph/core/errors.h"
#include "multimorph/io/detail/readers.h"

namespace mm::detail {

void fail(const std::string& message) { throw FormatError(message); }

void fail_at(const char* begin, const char* at, const std::string& message) {
  const long line = 1 + std::count(begin, at, '\n');
  throw FormatError("line " + std::to_string(line) + ": " + message);
}

std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 32;
  std::string s = "'";
  for (std::size_t i = 0; i < std::min(token.size(), kMax); ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 32 && c < 127) {
      s += static_cast<char>(c);
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      s += "\\x";
      s += kHex[c >> 4];
      s += kHex[c & 15];
    }
  }
  if (token.size() > kMax) s += "...";
  return s + "'";
}

namespace {

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void io_fail(const std::filesystem::path& path, const std::string& problem) {
  throw IoError(path.string() + ": " + problem);
}

}  // namespace

FileBytes read_file(const std::filesystem::path& path) {
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) io_fail(path, std::strerror(errno));
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) io_fail(path, std::strerror(errno));
  if (S_ISDIR(st.st_mode)) io_fail(path, "is a directory");

  FileBytes bytes;
  if (S_ISREG(st.st_mode)) {
    bytes.size = static_cast<std::size_t>(st.st_size);
    bytes.data.reset(new char[std::max<std::size_t>(bytes.size, 1)]);
    std::size_t done = 0;
    while (done < bytes.size) {
      const ssize_t got = ::read(file.fd, bytes.data.get() + done, bytes.size - done);
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) io_fail(path, std::strerror(errno));
      if (got == 0) break;  // shrank while reading
      done += static_cast<std::size_t>(got);
    }
    bytes.size = done;
    return bytes;
  }
  // A pipe or device: read until EOF, within a bound (a mesh file, not /dev/zero).
  constexpr std::size_t kMaxStream = std::size_t{1} << 32;
  std::string buffer;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t got = ::read(file.fd, chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) io_fail(path, std::strerror(errno));
    if (got == 0) break;
    buffer.append(chunk, static_cast<std::size_t>(got));
    if (buffer.size() > kMaxStream) io_fail(path, "stream longer than 4 GiB");
  }
  bytes.size = buffer.size();
  bytes.data.reset(new char[std::max<std::size_t>(bytes.size, 1)]);
  std::memcpy(bytes.data.get(), buffer.data(), bytes.size);
  return bytes;
}

std::string_view decode_text(std::string_view bytes, std::string& storage) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) return bytes.substr(3);
  if (bytes.size() >= 2 && ((byte(0) == 0xFF && byte(1) == 0xFE) || (byte(0) == 0xFE && byte(1) == 0xFF))) {
    const bool little = byte(0) == 0xFF;
    storage.clear();
    storage.reserve(bytes.size() / 2);
    for (std::size_t i = 2; i + 1 < bytes.size(); i += 2) {
      const unsigned unit = little ? byte(i) | (byte(i + 1) << 8) : (byte(i) << 8) | byte(i + 1);
      if (unit >= 0xDC00 && unit < 0xE000) continue;  // second half of a surrogate pair
      storage += unit < 128 ? static_cast<char>(unit) : '?';
    }
    return storage;
  }
  return bytes;
}

void append_faces(PolygonSoup&& soup, std::span<const Vec3> positions, int index_base, int offset,
                  std::vector<Tri>& out) {
  const auto nv = static_cast<std::int64_t>(positions.size());
  // The face number (1-based, in file order) of triangle t or of polygon p.
  const auto triangle_number = [&](std::size_t t) {
    const auto polygons_before = std::upper_bound(soup.polygons.begin(), soup.polygons.end(), t,
                                                  [](std::size_t x, const PolygonSoup::Polygon& p) { return x < p.before; }) -
                                 soup.polygons.begin();
    return t + static_cast<std::size_t>(polygons_before) + 1;
  };
  const auto bad_index = [&](std::size_t face, int v) {
    fail("face " + std::to_string(face) + " references vertex " + std::to_string(std::int64_t{v} + index_base) +
         " of " + std::to_string(nv));
  };
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const Tri& f = soup.triangles[t];
    // One unsigned comparison per corner: negative indices wrap to huge values.
    if (static_cast<std::uint64_t>(static_cast<std::uint32_t>(f[0])) >= static_cast<std::uint64_t>(nv) ||
        static_cast<std::uint64_t>(static_cast<std::uint32_t>(f[1])) >= static_cast<std::uint64_t>(nv) ||
        static_cast<std::uint64_t>(static_cast<std::uint32_t>(f[2])) >= static_cast<std::uint64_t>(nv)) {
      for (const int v : f) {
        if (v < 0 || v >= nv) bad_index(triangle_number(t), v);
      }
    }
  }
  std::size_t c = 0;
  for (std::size_t p = 0; p < soup.polygons.size(); ++p) {
    const int n = soup.polygons[p].size;
    const std::size_t face = soup.polygons[p].before + p + 1;
    if (n < 3) fail("face " + std::to_string(face) + " has " + std::to_string(n) + " vertices (needs at least 3)");
    for (int k = 0; k < n; ++k) {
      const int v = soup.polygon_corners[c + static_cast<std::size_t>(k)];
      if (v < 0 || v >= nv) bad_index(face, v);
    }
    c += static_cast<std::size_t>(n);
  }

  if (soup.polygons.empty() && offset == 0 && out.empty()) {
    out = std::move(soup.triangles);
    return;
  }
  const std::size_t needed = out.size() + soup.triangles.size() + soup.polygon_corners.size();
  // Called once per shape by the VRML reader: grow geometrically, never to the exact size.
  if (needed > out.capacity()) out.reserve(std::max(needed, 2 * out.capacity()));
  const auto shifted = [offset](const Tri& t) { return Tri{t[0] + offset, t[1] + offset, t[2] + offset}; };
  std::vector<Tri> local;
  std::size_t next_triangle = 0;
  c = 0;
  for (const PolygonSoup::Polygon& polygon : soup.polygons) {
    for (; next_triangle < polygon.before; ++next_triangle) out.push_back(shifted(soup.triangles[next_triangle]));
    local.clear();
    triangulate_polygon(std::span(soup.polygon_corners).subspan(c, static_cast<std::size_t>(polygon.size)), positions,
                        local);
    c += static_cast<std::size_t>(polygon.size);
    for (const Tri& t : local) out.push_back(shifted(t));
  }
  for (; next_triangle < soup.triangles.size(); ++next_triangle) out.push_back(shifted(soup.triangles[next_triangle]));
}

}  // namespace mm::detail
