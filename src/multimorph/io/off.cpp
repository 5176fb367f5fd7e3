// Geomview OFF: an optional [ST][C][N][4][n]OFF keyword, counts "V F E", V vertex lines
// (x y z, then normal / colour / texture columns, ignored), F faces "n i0 .. in-1 [colour]".
// '#' starts a comment anywhere. Binary OFF is not read.
#include <climits>

#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm::detail {
namespace {

class OffParser {
 public:
  explicit OffParser(std::string_view text) : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()) {}

  TriMesh parse(ReadInfo& info) {
    int dimension = 3;
    bool homogeneous = false;
    const std::string_view first = peek_token();
    if (first.empty()) fail("no OFF header or counts");
    if (first.size() >= 3 && first.substr(first.size() - 3) == "OFF") {
      std::string_view prefix = first.substr(0, first.size() - 3);
      bool dimension_given = false;
      const auto strip = [&](std::string_view flag) {
        if (prefix.substr(0, flag.size()) != flag) return false;
        prefix.remove_prefix(flag.size());
        return true;
      };
      strip("ST");
      strip("C");
      strip("N");
      homogeneous = strip("4");
      dimension_given = strip("n");
      if (!prefix.empty()) fail("unknown OFF keyword " + quote(first));
      p_ += first.size();
      if (peek_token() == "BINARY") fail("binary OFF is not supported");
      if (dimension_given) {
        dimension = static_cast<int>(read_count("dimension"));
        if (dimension != 3) fail("nOFF with dimension " + std::to_string(dimension) + " (only 3 is supported)");
      }
      // A variant (NOFF, COFF, STOFF, 4OFF...) is a fact about the file, not a warning: its
      // normals, colours and texture coordinates are simply not needed.
      if (first != "OFF") info.encoding = std::string(first);
    }
    const std::int64_t nv = read_count("vertex count");
    const std::int64_t nf = read_count("face count");
    skip_rest_of_line();  // the edge count, unused

    // Counts are checked against the bytes left before anything is allocated.
    const auto left = static_cast<std::int64_t>(end_ - p_);
    if (nv > left / 6) {
      fail("header claims " + std::to_string(nv) + " vertices but only " + std::to_string(left) + " bytes follow");
    }
    if (nf > left / 2) {
      fail("header claims " + std::to_string(nf) + " faces but only " + std::to_string(left) + " bytes follow");
    }
    TriMesh mesh;
    mesh.positions.reserve(static_cast<std::size_t>(nv));
    for (std::int64_t i = 0; i < nv; ++i) {
      Vec3 x;
      for (int k = 0; k < 3; ++k) x[k] = read_number(nv, i, "vertices");
      if (homogeneous) {
        const double w = read_number(nv, i, "vertices");
        if (w != 0.0) x /= w;
      }
      mesh.positions.push_back(x);
      skip_rest_of_line();
    }
    PolygonSoup soup;
    soup.triangles.reserve(static_cast<std::size_t>(nf));
    for (std::int64_t i = 0; i < nf; ++i) {
      const std::int64_t n = read_int(nf, i);
      if (n < 3 || n > INT_MAX) {
        fail_at(begin_, p_, "face " + std::to_string(i + 1) + " has " + std::to_string(n) +
                                " vertices (needs at least 3)");
      }
      soup.begin_face();
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t v = read_int(nf, i);
        if (v < 0 || v >= nv) {
          fail_at(begin_, p_, "face " + std::to_string(i + 1) + " references vertex " + std::to_string(v) + " of " +
                                  std::to_string(nv));
        }
        soup.corner(static_cast<int>(v));
      }
      soup.end_face();
      skip_rest_of_line();  // face colour
    }
    append_faces(std::move(soup), mesh.positions, 0, 0, mesh.triangles);
    return mesh;
  }

 private:
  // Skips blanks, newlines and comments; stops at the next token (or end).
  void skip_gaps() {
    for (;;) {
      p_ = skip_spaces(p_, end_);
      if (p_ == end_ || *p_ != '#') return;
      while (p_ != end_ && *p_ != '\n') ++p_;
    }
  }
  std::string_view peek_token() {
    skip_gaps();
    const char* q = p_;
    while (q != end_ && !is_space(*q) && *q != '#') ++q;
    return {p_, static_cast<std::size_t>(q - p_)};
  }
  void skip_rest_of_line() {
    while (p_ != end_ && *p_ != '\n') ++p_;
  }
  bool at_token_end(const char* q) const { return q == end_ || is_space(*q) || *q == '#'; }
  [[noreturn]] void truncated(std::int64_t expected, std::int64_t done, const char* what) const {
    fail("truncated: expected " + std::to_string(expected) + " " + what + ", file ends after " + std::to_string(done));
  }

  std::int64_t read_count(const char* what) {
    skip_gaps();
    std::int64_t n = 0;
    const char* q = parse_int64(p_, end_, n);
    if (q == nullptr || !at_token_end(q) || n < 0) {
      fail_at(begin_, p_, std::string("expected the ") + what + ", found " + quote(token_at(p_, end_)));
    }
    p_ = q;
    return n;
  }
  double read_number(std::int64_t expected, std::int64_t done, const char* what) {
    skip_gaps();
    if (p_ == end_) truncated(expected, done, what);
    double x = 0;
    const char* q = parse_double(p_, end_, x);
    if (q == nullptr || !at_token_end(q)) {
      fail_at(begin_, p_, "expected a coordinate, found " + quote(token_at(p_, end_)));
    }
    p_ = q;
    return x;
  }
  std::int64_t read_int(std::int64_t expected, std::int64_t done) {
    skip_gaps();
    if (p_ == end_) truncated(expected, done, "faces");
    std::int64_t v = 0;
    const char* q = parse_int64(p_, end_, v);
    if (q == nullptr || !at_token_end(q)) {
      fail_at(begin_, p_, "expected a vertex index, found " + quote(token_at(p_, end_)));
    }
    p_ = q;
    return v;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
};

}  // namespace

TriMesh read_off(std::string_view bytes, ReadInfo& info) {
  std::string storage;
  const std::string_view text = decode_text(bytes, storage);
  info.format = "off";
  return OffParser(text).parse(info);
}

}  // namespace mm::detail
