// Wavefront OBJ: `v x y z [w | r g b]` and `f v[/vt][/vn] ...` (1-based, or negative = relative
// to the vertices so far). Every other statement is ignored; '\' continues a line.
#include <climits>

#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm::detail {
namespace {

class ObjParser {
 public:
  explicit ObjParser(std::string_view text) : begin_(text.data()), end_(text.data() + text.size()) {}

  TriMesh parse() {
    TriMesh mesh;
    PolygonSoup soup;
    const char* p = begin_;
    while (p != end_) {
      p = skip_blanks(p, end_);
      if (p == end_) break;
      const char c = *p;
      const bool statement_end = p + 1 == end_ || is_space(p[1]);
      if (c == 'v' && statement_end) {
        p = parse_vertex(p + 1, mesh.positions);
      } else if (c == 'f' && statement_end) {
        p = parse_face(p, p + 1, static_cast<long long>(mesh.positions.size()), soup);
      } else {
        p = skip_statement(p);
      }
    }
    append_faces(std::move(soup), mesh.positions, 1, 0, mesh.triangles);
    return mesh;
  }

 private:
  // Blanks, and a '\' that ends the line (the statement goes on on the next line).
  const char* skip_gap(const char* p) const {
    for (;;) {
      p = skip_blanks(p, end_);
      if (p == end_ || *p != '\\') return p;
      const char* q = skip_blanks(p + 1, end_);
      if (q == end_ || *q != '\n') return p;
      p = q + 1;
    }
  }
  bool at_statement_end(const char* p) const { return p == end_ || *p == '\n' || *p == '#'; }
  bool at_token_end(const char* p) const { return p == end_ || is_space(*p) || *p == '#' || *p == '\\'; }

  const char* skip_statement(const char* p) const {
    for (;;) {
      while (p != end_ && *p != '\n') ++p;
      if (p == end_) return p;
      const char* q = p;  // continued when the last non-blank before '\n' is '\'
      while (q != begin_ && is_blank(q[-1])) --q;
      ++p;
      if (q == begin_ || q[-1] != '\\') return p;
    }
  }

  [[noreturn]] void bad_token(const char* p, const char* what) const {
    fail_at(begin_, p, std::string("expected ") + what + ", found " + quote(token_at(p, end_)));
  }

  const char* parse_vertex(const char* p, std::vector<Vec3>& positions) const {
    Vec3 x;
    for (int k = 0; k < 3; ++k) {
      p = skip_gap(p);
      if (at_statement_end(p)) fail_at(begin_, p, "vertex with fewer than 3 coordinates");
      const char* q = parse_double(p, end_, x[k]);
      if (q == nullptr || !at_token_end(q)) bad_token(p, "a coordinate");
      p = q;
    }
    positions.push_back(x);
    for (;;) {  // w, or vertex colours: numbers too
      p = skip_gap(p);
      if (at_statement_end(p)) break;
      double extra = 0;
      const char* q = parse_double(p, end_, extra);
      if (q == nullptr || !at_token_end(q)) bad_token(p, "a number");
      p = q;
    }
    return skip_statement(p);
  }

  const char* parse_face(const char* start, const char* p, long long num_vertices, PolygonSoup& soup) const {
    soup.begin_face();
    for (;;) {
      p = skip_gap(p);
      if (at_statement_end(p)) break;
      std::int64_t index = 0;
      const char* q = parse_int64(p, end_, index);
      if (q == nullptr) bad_token(p, "a vertex index");
      while (q != end_ && *q == '/') {  // texture and normal indices: checked, not used
        ++q;
        std::int64_t ignored = 0;
        if (q != end_ && *q != '/' && !at_token_end(q)) {
          q = parse_int64(q, end_, ignored);
          if (q == nullptr) bad_token(p, "a vertex index");
        }
      }
      if (!at_token_end(q)) bad_token(p, "a vertex index");
      if (index == 0) fail_at(begin_, p, "vertex index 0 (OBJ counts from 1)");
      const long long resolved = index > 0 ? index - 1 : num_vertices + index;
      if (resolved < 0) {
        fail_at(begin_, p, "relative index " + std::to_string(index) + " points before the first vertex");
      }
      if (resolved > INT_MAX) fail_at(begin_, p, "vertex index " + std::to_string(index) + " is too large");
      soup.corner(static_cast<int>(resolved));
      p = q;
    }
    const int count = soup.end_face();
    if (count < 3) {
      fail_at(begin_, start, "face with " + std::to_string(count) + " vertices (needs at least 3)");
    }
    return skip_statement(p);
  }

  const char* begin_;
  const char* end_;
};

}  // namespace

TriMesh read_obj(std::string_view bytes, ReadInfo& info) {
  std::string storage;
  const std::string_view text = decode_text(bytes, storage);
  info.format = "obj";
  return ObjParser(text).parse();
}

}  // namespace mm::detail
