// Stanford PLY: ascii, binary_little_endian, binary_big_endian. Reads vertex x/y/z of any scalar
// type and the face list `vertex_indices` (or `vertex_index`), or `tristrips`; every other
// element and property is skipped by its declared type.
#include <bit>
#include <climits>
#include <cstring>

#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm::detail {
namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class Encoding { Ascii, LittleEndian, BigEndian };

constexpr std::size_t type_size(PlyType t) {
  constexpr std::size_t kSizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return kSizes[static_cast<int>(t)];
}
constexpr bool is_integral(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

bool parse_type(std::string_view s, PlyType& t) {
  struct Name {
    std::string_view name;
    PlyType type;
  };
  static constexpr Name kNames[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const Name& n : kNames) {
    if (n.name == s) {
      t = n.type;
      return true;
    }
  }
  return false;
}

struct Property {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::UInt8;
  PlyType type = PlyType::Float32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  [[nodiscard]] std::string plural() const {
    if (name == "vertex") return "vertices";
    if (name == "face") return "faces";
    return "'" + name + "' elements";
  }
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;
  std::vector<int> ignored_lines;  // header lines with an unknown keyword
};

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> words;
  const char* p = line.data();
  const char* end = p + line.size();
  for (;;) {
    p = skip_blanks(p, end);
    if (p == end) break;
    const char* q = p;
    while (q != end && !is_blank(*q)) ++q;
    words.emplace_back(p, static_cast<std::size_t>(q - p));
    p = q;
  }
  return words;
}

Header parse_header(std::string_view bytes) {
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n") fail("not a PLY file (no 'ply' line)");
  Header header;
  bool have_format = false;
  std::size_t pos = bytes.find('\n') + 1;
  for (int line_number = 2;; ++line_number) {
    if (pos >= bytes.size()) fail("header has no end_header line");
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    const std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    const auto words = split_blanks(line);
    const auto bad = [&](const std::string& what) {
      fail("header line " + std::to_string(line_number) + ": " + what);
    };
    if (words.empty()) continue;
    const std::string_view key = words[0];
    if (key == "end_header") {
      header.data_offset = std::min(pos, bytes.size());
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (words.size() < 2) bad("format without a name");
      if (words[1] == "ascii") {
        header.encoding = Encoding::Ascii;
      } else if (words[1] == "binary_little_endian") {
        header.encoding = Encoding::LittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.encoding = Encoding::BigEndian;
      } else {
        bad("unknown format " + quote(words[1]));
      }
      have_format = true;
    } else if (key == "element") {
      if (words.size() < 3) bad("element needs a name and a count");
      Element e;
      e.name = words[1];
      std::int64_t count = 0;
      const char* end = words[2].data() + words[2].size();
      if (parse_int64(words[2].data(), end, count) != end || count < 0) bad("bad element count " + quote(words[2]));
      e.count = static_cast<std::uint64_t>(count);
      header.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (header.elements.empty()) bad("property before any element");
      Property prop;
      if (words.size() >= 2 && words[1] == "list") {
        if (words.size() < 5) bad("list property needs a count type, an item type and a name");
        if (!parse_type(words[2], prop.count_type)) bad("unknown type " + quote(words[2]));
        if (!parse_type(words[3], prop.type)) bad("unknown type " + quote(words[3]));
        if (!is_integral(prop.count_type)) bad("list count of type " + quote(words[2]));
        prop.list = true;
        prop.name = words[4];
      } else {
        if (words.size() < 3) bad("property needs a type and a name");
        if (!parse_type(words[1], prop.type)) bad("unknown type " + quote(words[1]));
        prop.name = words[2];
      }
      header.elements.back().properties.push_back(std::move(prop));
    } else {
      // Not PLY, but some exporters write a free-text line (Blender 2.4 "Created by ...").
      header.ignored_lines.push_back(line_number);
    }
  }
  if (!have_format) fail("header has no format line");
  return header;
}

// What the reader keeps of an element.
enum class Role { Skip, Vertex, Face, Strips };

struct Layout {
  Role role = Role::Skip;
  int x = -1, y = -1, z = -1;  // vertex: property numbers of the coordinates
  int indices = -1;            // face / strips: property number of the index list
};

Layout layout_of(const Element& e) {
  Layout l;
  const auto find = [&](std::string_view name, bool list) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      if (e.properties[i].name == name && e.properties[i].list == list) return static_cast<int>(i);
    }
    return -1;
  };
  if (e.name == "vertex") {
    l.x = find("x", false);
    l.y = find("y", false);
    l.z = find("z", false);
    if (l.x < 0 || l.y < 0 || l.z < 0) fail("vertex element has no scalar x, y and z");
    l.role = Role::Vertex;
  } else if (e.name == "face" || e.name == "tristrips") {
    l.indices = find("vertex_indices", true);
    if (l.indices < 0) l.indices = find("vertex_index", true);
    if (l.indices < 0) fail(e.name + " element has no vertex_indices list");
    if (!is_integral(e.properties[l.indices].type)) fail(e.name + " vertex_indices are not integers");
    l.role = e.name == "face" ? Role::Face : Role::Strips;
  }
  return l;
}

// Triangles of a strip (-1 restarts it), every other one flipped to keep the orientation.
void add_strip(std::span<const std::int64_t> strip, PolygonSoup& soup) {
  std::size_t start = 0;
  for (std::size_t k = 0; k < strip.size(); ++k) {
    if (strip[k] < 0) {
      start = k + 1;
      continue;
    }
    const std::size_t j = k - start;
    if (j < 2) continue;
    const auto a = static_cast<int>(strip[k - 2]), b = static_cast<int>(strip[k - 1]), c = static_cast<int>(strip[k]);
    if (a == b || b == c || a == c) continue;
    if (j % 2 == 0) {
      soup.add_triangle(a, b, c);
    } else {
      soup.add_triangle(b, a, c);
    }
  }
}

class PlyReader {
 public:
  PlyReader(std::string_view bytes, Header header)
      : header_(std::move(header)),
        begin_(bytes.data()),
        p_(bytes.data() + header_.data_offset),
        end_(bytes.data() + bytes.size()),
        swap_(header_.encoding == Encoding::BigEndian) {
    for (const Element& e : header_.elements) {
      if (e.name == "vertex") num_vertices_ = e.count;
    }
  }

  TriMesh read() {
    TriMesh mesh;
    PolygonSoup soup;
    bool have_vertices = false;
    for (const Element& e : header_.elements) {
      const Layout layout = layout_of(e);
      if (layout.role == Role::Vertex) {
        if (have_vertices) fail("more than one vertex element");
        have_vertices = true;
      }
      if (header_.encoding == Encoding::Ascii) {
        read_ascii(e, layout, mesh.positions, soup);
      } else {
        read_binary(e, layout, mesh.positions, soup);
      }
    }
    if (!have_vertices) fail("no vertex element");
    append_faces(std::move(soup), mesh.positions, 0, 0, mesh.triangles);
    return mesh;
  }

 private:
  [[noreturn]] void truncated(const Element& e, std::uint64_t done) const {
    fail("truncated: expected " + std::to_string(e.count) + " " + e.plural() + ", file ends after " +
         std::to_string(done));
  }
  void check_index(std::int64_t v, std::size_t face) const {
    if (v < 0 || v >= static_cast<std::int64_t>(num_vertices_) || v > INT_MAX) {
      fail("face " + std::to_string(face + 1) + " references vertex " + std::to_string(v) + " of " +
           std::to_string(num_vertices_));
    }
  }
  // Capacity to reserve for `count` records of at least `min_bytes` each in the bytes left.
  std::size_t plausible(std::uint64_t count, std::size_t min_bytes) const {
    const auto left = static_cast<std::uint64_t>(end_ - p_) / std::max<std::size_t>(min_bytes, 1);
    return static_cast<std::size_t>(std::min(count, left));
  }

  // ---- binary ----
  template <class T>
  T load(const char* p) const {
    T value;
    std::memcpy(&value, p, sizeof(T));
    if (swap_) {
      if constexpr (sizeof(T) == 2) {
        value = std::bit_cast<T>(__builtin_bswap16(std::bit_cast<std::uint16_t>(value)));
      } else if constexpr (sizeof(T) == 4) {
        value = std::bit_cast<T>(__builtin_bswap32(std::bit_cast<std::uint32_t>(value)));
      } else if constexpr (sizeof(T) == 8) {
        value = std::bit_cast<T>(__builtin_bswap64(std::bit_cast<std::uint64_t>(value)));
      }
    }
    return value;
  }
  double load_double(const char* p, PlyType t) const {
    switch (t) {
      case PlyType::Int8: return load<std::int8_t>(p);
      case PlyType::UInt8: return load<std::uint8_t>(p);
      case PlyType::Int16: return load<std::int16_t>(p);
      case PlyType::UInt16: return load<std::uint16_t>(p);
      case PlyType::Int32: return load<std::int32_t>(p);
      case PlyType::UInt32: return load<std::uint32_t>(p);
      case PlyType::Float32: return load<float>(p);
      case PlyType::Float64: return load<double>(p);
    }
    return 0;
  }
  std::int64_t load_int(const char* p, PlyType t) const {
    switch (t) {
      case PlyType::Int8: return load<std::int8_t>(p);
      case PlyType::UInt8: return load<std::uint8_t>(p);
      case PlyType::Int16: return load<std::int16_t>(p);
      case PlyType::UInt16: return load<std::uint16_t>(p);
      case PlyType::Int32: return load<std::int32_t>(p);
      case PlyType::UInt32: return load<std::uint32_t>(p);
      default: return -1;  // not reached: the header only allows integral counts and indices
    }
  }

  void read_binary(const Element& e, const Layout& layout, std::vector<Vec3>& positions, PolygonSoup& soup) {
    if (e.properties.empty()) return;
    bool fixed = true;
    std::size_t min_record = 0;
    for (const Property& prop : e.properties) {
      fixed = fixed && !prop.list;
      min_record += type_size(prop.list ? prop.count_type : prop.type);
    }
    if (fixed) return read_binary_fixed(e, layout, min_record, positions);

    if (layout.role == Role::Face && e.properties.size() == 1) {
      // The usual layout (one index list): a loop specialized for its two types.
      return with_integer_type(e.properties[0].count_type, [&](auto count) {
        with_integer_type(e.properties[0].type, [&](auto index) {
          read_faces<decltype(count), decltype(index)>(e, soup);
        });
      });
    }
    const auto left = [&] { return static_cast<std::size_t>(end_ - p_); };
    if (layout.role == Role::Face) soup.triangles.reserve(plausible(e.count, min_record));
    if (layout.role == Role::Vertex) positions.reserve(plausible(e.count, min_record));
    std::vector<std::int64_t> strip;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      Vec3 x = Vec3::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        const int kk = static_cast<int>(k);
        if (!prop.list) {
          if (left() < type_size(prop.type)) truncated(e, i);
          if (kk == layout.x) x[0] = load_double(p_, prop.type);
          if (kk == layout.y) x[1] = load_double(p_, prop.type);
          if (kk == layout.z) x[2] = load_double(p_, prop.type);
          p_ += type_size(prop.type);
          continue;
        }
        if (left() < type_size(prop.count_type)) truncated(e, i);
        const std::int64_t n = load_int(p_, prop.count_type);
        p_ += type_size(prop.count_type);
        if (n < 0 || n > INT_MAX) {
          fail(e.name + " " + std::to_string(i + 1) + " has a list of " + std::to_string(n) + " items");
        }
        const std::size_t item = type_size(prop.type);
        if (static_cast<std::uint64_t>(n) > left() / item) truncated(e, i);
        if (kk == layout.indices && layout.role == Role::Face) {
          soup.begin_face();
          for (std::int64_t j = 0; j < n; ++j) {
            const std::int64_t v = load_int(p_ + j * item, prop.type);
            check_index(v, i);
            soup.corner(static_cast<int>(v));
          }
          soup.end_face();
        } else if (kk == layout.indices && layout.role == Role::Strips) {
          strip.clear();
          for (std::int64_t j = 0; j < n; ++j) {
            const std::int64_t v = load_int(p_ + j * item, prop.type);
            if (v != -1) check_index(v, i);
            strip.push_back(v);
          }
          add_strip(strip, soup);
        }
        p_ += static_cast<std::size_t>(n) * item;
      }
      if (layout.role == Role::Vertex) positions.push_back(x);
    }
  }

  template <class F>
  static void with_integer_type(PlyType t, F&& f) {
    switch (t) {
      case PlyType::Int8: return f(std::int8_t{});
      case PlyType::UInt8: return f(std::uint8_t{});
      case PlyType::Int16: return f(std::int16_t{});
      case PlyType::UInt16: return f(std::uint16_t{});
      case PlyType::Int32: return f(std::int32_t{});
      case PlyType::UInt32: return f(std::uint32_t{});
      default: fail("list of non-integer type");  // the header only allows integral counts and indices
    }
  }

  template <class Count, class Index>
  void read_faces(const Element& e, PolygonSoup& soup) {
    constexpr std::size_t kCount = sizeof(Count), kIndex = sizeof(Index);
    soup.triangles.reserve(plausible(e.count, kCount + 3 * kIndex));
    // Valid indices are below both the vertex count and INT_MAX + 1; negatives wrap above.
    const std::uint64_t limit = std::min<std::uint64_t>(num_vertices_, std::uint64_t{INT_MAX} + 1);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      const auto left = static_cast<std::size_t>(end_ - p_);
      if (left < kCount) truncated(e, i);
      const std::int64_t n = load<Count>(p_);
      if (n < 0 || n > INT_MAX) {
        fail("face " + std::to_string(i + 1) + " has a list of " + std::to_string(n) + " items");
      }
      if (static_cast<std::uint64_t>(n) > (left - kCount) / kIndex) truncated(e, i);
      const char* q = p_ + kCount;
      if (n == 3) {
        const std::int64_t a = load<Index>(q), b = load<Index>(q + kIndex), c = load<Index>(q + 2 * kIndex);
        if (static_cast<std::uint64_t>(a) >= limit || static_cast<std::uint64_t>(b) >= limit ||
            static_cast<std::uint64_t>(c) >= limit) {
          for (const std::int64_t v : {a, b, c}) check_index(v, i);
        }
        soup.add_triangle(static_cast<int>(a), static_cast<int>(b), static_cast<int>(c));
      } else {
        soup.begin_face();
        for (std::int64_t k = 0; k < n; ++k) {
          const std::int64_t v = load<Index>(q + k * kIndex);
          check_index(v, i);
          soup.corner(static_cast<int>(v));
        }
        soup.end_face();
      }
      p_ = q + static_cast<std::size_t>(n) * kIndex;
    }
  }

  void read_binary_fixed(const Element& e, const Layout& layout, std::size_t record,
                         std::vector<Vec3>& positions) {
    const auto available = static_cast<std::uint64_t>(end_ - p_) / record;
    if (available < e.count) truncated(e, available);
    if (layout.role == Role::Vertex) {
      std::size_t offset[3];
      PlyType type[3];
      const int axes[3] = {layout.x, layout.y, layout.z};
      for (int a = 0; a < 3; ++a) {
        type[a] = e.properties[axes[a]].type;
        offset[a] = 0;
        for (int k = 0; k < axes[a]; ++k) offset[a] += type_size(e.properties[k].type);
      }
      const auto n = static_cast<std::size_t>(e.count);
      positions.resize(n);
      const bool plain_floats = !swap_ && type[0] == PlyType::Float32 && type[1] == PlyType::Float32 &&
                                type[2] == PlyType::Float32;
      const bool plain_doubles = !swap_ && type[0] == PlyType::Float64 && type[1] == PlyType::Float64 &&
                                 type[2] == PlyType::Float64;
      if (plain_doubles) {
        for (std::size_t i = 0; i < n; ++i) {
          const char* r = p_ + i * record;
          double xyz[3];
          std::memcpy(&xyz[0], r + offset[0], 8);
          std::memcpy(&xyz[1], r + offset[1], 8);
          std::memcpy(&xyz[2], r + offset[2], 8);
          positions[i] = Vec3(xyz[0], xyz[1], xyz[2]);
        }
      } else if (plain_floats) {
        for (std::size_t i = 0; i < n; ++i) {
          const char* r = p_ + i * record;
          float xyz[3];
          std::memcpy(&xyz[0], r + offset[0], 4);
          std::memcpy(&xyz[1], r + offset[1], 4);
          std::memcpy(&xyz[2], r + offset[2], 4);
          positions[i] = Vec3(xyz[0], xyz[1], xyz[2]);
        }
      } else {
        for (std::size_t i = 0; i < n; ++i) {
          const char* r = p_ + i * record;
          positions[i] = Vec3(load_double(r + offset[0], type[0]), load_double(r + offset[1], type[1]),
                              load_double(r + offset[2], type[2]));
        }
      }
    }
    p_ += static_cast<std::size_t>(e.count) * record;
  }

  // ---- ascii ----
  const char* next_number(const Element& e, std::uint64_t i) {
    p_ = skip_spaces(p_, end_);
    if (p_ == end_) truncated(e, i);
    return p_;
  }
  double ascii_double(const Element& e, std::uint64_t i) {
    const char* p = next_number(e, i);
    double value = 0;
    const char* q = parse_double(p, end_, value);
    if (q == nullptr || (q != end_ && !is_space(*q))) {
      fail_at(begin_, p, "expected a number, found " + quote(token_at(p, end_)));
    }
    p_ = q;
    return value;
  }
  std::int64_t ascii_int(const Element& e, std::uint64_t i) {
    const char* p = next_number(e, i);
    std::int64_t value = 0;
    const char* q = parse_int64(p, end_, value);
    if (q == nullptr || (q != end_ && !is_space(*q))) {
      fail_at(begin_, p, "expected an integer, found " + quote(token_at(p, end_)));
    }
    p_ = q;
    return value;
  }

  void read_ascii(const Element& e, const Layout& layout, std::vector<Vec3>& positions, PolygonSoup& soup) {
    if (e.properties.empty()) return;
    const std::size_t min_record = 2 * e.properties.size();  // a digit and a separator each
    if (layout.role == Role::Vertex) positions.reserve(plausible(e.count, min_record));
    if (layout.role == Role::Face) soup.triangles.reserve(plausible(e.count, min_record));
    std::vector<std::int64_t> strip;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      Vec3 x = Vec3::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        const int kk = static_cast<int>(k);
        if (!prop.list) {
          const double value = ascii_double(e, i);
          if (kk == layout.x) x[0] = value;
          if (kk == layout.y) x[1] = value;
          if (kk == layout.z) x[2] = value;
          continue;
        }
        const std::int64_t n = ascii_int(e, i);
        if (n < 0 || n > INT_MAX) fail(e.name + " " + std::to_string(i + 1) + " has a list of " + std::to_string(n) + " items");
        if (static_cast<std::uint64_t>(n) > static_cast<std::uint64_t>(end_ - p_) / 2) truncated(e, i);
        const bool faces = kk == layout.indices && layout.role == Role::Face;
        const bool strips = kk == layout.indices && layout.role == Role::Strips;
        strip.clear();
        if (faces) soup.begin_face();
        for (std::int64_t j = 0; j < n; ++j) {
          if (faces || strips) {
            const std::int64_t v = ascii_int(e, i);
            if (faces || v != -1) check_index(v, i);
            if (faces) soup.corner(static_cast<int>(v));
            if (strips) strip.push_back(v);
          } else {
            ascii_double(e, i);
          }
        }
        if (faces) soup.end_face();
        if (strips) add_strip(strip, soup);
      }
      if (layout.role == Role::Vertex) positions.push_back(x);
    }
  }

  Header header_;
  const char* begin_;
  const char* p_;
  const char* end_;
  bool swap_;
  std::uint64_t num_vertices_ = 0;
};

}  // namespace

TriMesh read_ply(std::string_view bytes, ReadInfo& info) {
  Header header = parse_header(bytes);
  info.format = "ply";
  info.encoding = header.encoding == Encoding::Ascii          ? "ascii"
                  : header.encoding == Encoding::LittleEndian ? "binary_little_endian"
                                                              : "binary_big_endian";
  for (const int line : header.ignored_lines) {
    info.notes.push_back("ignored header line " + std::to_string(line) + " (unknown keyword)");
  }
  return PlyReader(bytes, std::move(header)).read();
}

}  // namespace mm::detail
