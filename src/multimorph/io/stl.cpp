// STL, binary or ascii. Binary when the size is exactly 84 + 50 n (n at byte 80), or when the
// file does not start with "solid" followed by text; ascii otherwise. STL stores every triangle
// with its own three corners: exact duplicates are welded.
#include <cstring>

#include "multimorph/core/weld.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm::detail {
namespace {

std::uint32_t load_u32(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}
float load_f32(const char* p) {
  const std::uint32_t bits = load_u32(p);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

bool starts_with_solid(std::string_view bytes) {
  const char* p = skip_spaces(bytes.data(), bytes.data() + bytes.size());
  const std::string_view rest(p, static_cast<std::size_t>(bytes.data() + bytes.size() - p));
  return rest.substr(0, 5) == "solid" && (rest.size() == 5 || is_space(rest[5]));
}

// Binary headers may start with "solid" too; text has no control bytes besides whitespace.
bool looks_like_text(std::string_view bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 1024);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 32 && !is_space(static_cast<char>(c))) return false;
  }
  return true;
}

TriMesh read_binary(std::string_view bytes, ReadInfo& info) {
  if (bytes.size() < 84) fail("truncated: " + std::to_string(bytes.size()) + " bytes, a binary STL header has 84");
  const std::uint64_t n = load_u32(bytes.data() + 80);
  const std::uint64_t available = (bytes.size() - 84) / 50;
  if (available < n) {
    fail("truncated: expected " + std::to_string(n) + " triangles, file ends after " + std::to_string(available));
  }
  if (bytes.size() > 84 + 50 * n) {
    info.notes.push_back("ignored " + std::to_string(bytes.size() - 84 - 50 * n) + " bytes after the triangles");
  }
  TriMesh mesh;
  mesh.positions.resize(3 * n);
  mesh.triangles.resize(n);
  const char* p = bytes.data() + 84;
  for (std::size_t t = 0; t < n; ++t, p += 50) {
    for (int k = 0; k < 3; ++k) {
      const char* v = p + 12 + 12 * k;  // after the facet normal
      mesh.positions[3 * t + k] = Vec3(load_f32(v), load_f32(v + 4), load_f32(v + 8));
    }
    const int base = static_cast<int>(3 * t);
    mesh.triangles[t] = {base, base + 1, base + 2};
  }
  return mesh;
}

class AsciiParser {
 public:
  explicit AsciiParser(std::string_view text) : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()) {}

  TriMesh parse(ReadInfo& info) {
    TriMesh mesh;
    int solids = 0;
    std::vector<int> polygon;
    std::vector<Tri> triangles;
    while (true) {
      std::string_view word = next_word();
      if (word.empty()) break;
      if (word != "solid") fail_at(begin_, p_ - word.size(), "expected 'solid', found " + quote(word));
      skip_line_rest();  // the name
      ++solids;
      for (;;) {
        word = next_word();
        if (word.empty()) {
          info.notes.push_back("missing 'endsolid'");
          break;
        }
        if (word == "endsolid") {
          skip_line_rest();
          break;
        }
        if (word != "facet") fail_at(begin_, p_ - word.size(), "expected 'facet', found " + quote(word));
        expect("normal");
        for (int k = 0; k < 3; ++k) number();
        expect("outer");
        expect("loop");
        polygon.clear();
        for (;;) {
          word = next_word();
          if (word == "endloop") break;
          if (word.empty()) fail("truncated: file ends inside a facet");
          if (word != "vertex") fail_at(begin_, p_ - word.size(), "expected 'vertex', found " + quote(word));
          Vec3 x;
          for (int k = 0; k < 3; ++k) x[k] = number();
          polygon.push_back(mesh.num_vertices());
          mesh.positions.push_back(x);
        }
        expect("endfacet");
        if (polygon.size() < 3) fail_at(begin_, p_, "facet with " + std::to_string(polygon.size()) + " vertices");
        triangles.clear();
        triangulate_polygon(polygon, mesh.positions, triangles);
        mesh.triangles.insert(mesh.triangles.end(), triangles.begin(), triangles.end());
      }
    }
    if (solids == 0) fail("no 'solid'");
    info.meshes_merged = solids;
    if (solids > 1) info.notes.push_back("merged " + std::to_string(solids) + " solids");
    return mesh;
  }

 private:
  std::string_view next_word() {
    p_ = skip_spaces(p_, end_);
    const std::string_view w = token_at(p_, end_);
    p_ += w.size();
    return w;
  }
  void skip_line_rest() {
    while (p_ != end_ && *p_ != '\n') ++p_;
  }
  void expect(std::string_view keyword) {
    const std::string_view w = next_word();
    if (w != keyword) {
      if (w.empty()) fail("truncated: file ends where " + quote(keyword) + " was expected");
      fail_at(begin_, p_ - w.size(), "expected " + quote(keyword) + ", found " + quote(w));
    }
  }
  double number() {
    p_ = skip_spaces(p_, end_);
    if (p_ == end_) fail("truncated: file ends inside a facet");
    double x = 0;
    const char* q = parse_double(p_, end_, x);
    if (q == nullptr || (q != end_ && !is_space(*q))) {
      fail_at(begin_, p_, "expected a number, found " + quote(token_at(p_, end_)));
    }
    p_ = q;
    return x;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
};

}  // namespace

TriMesh read_stl(std::string_view bytes, ReadInfo& info) {
  info.format = "stl";
  const bool exact_binary_size = bytes.size() >= 84 && bytes.size() == 84 + 50 * std::uint64_t{load_u32(bytes.data() + 80)};
  const bool ascii = !exact_binary_size && starts_with_solid(bytes) && looks_like_text(bytes);
  TriMesh mesh;
  if (ascii) {
    std::string storage;
    mesh = AsciiParser(decode_text(bytes, storage)).parse(info);
    info.encoding = "ascii";
  } else {
    mesh = read_binary(bytes, info);
    info.encoding = "binary";
  }
  info.welded_vertices += weld_vertices(mesh, 0.0).merged_vertices;
  return mesh;
}

}  // namespace mm::detail
