// 3ds Max ASCII Scene Export (.ase): the *MESH of every *GEOMOBJECT (also inside *GROUP blocks),
// its *MESH_VERTEX_LIST and *MESH_FACE_LIST, merged into one mesh; every other block (scene,
// materials, normals, texture and colour vertices, animation, cameras, lights, helpers) is
// skipped by brace matching. The vertex lists are in world space already: *NODE_TM only records
// the node's frame (Assimp undoes it and applies it again, to float precision). 3ds Max is z-up;
// the scene is turned y-up, (x, y, z) -> (x, z, -y), as Assimp turns it: a file reads as it did
// when Assimp read ASE.
#include <climits>
#include <optional>

#include "multimorph/core/weld.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm::detail {
namespace {

constexpr int kMaxDepth = 256;  // nested *GROUP blocks
// The shortest *MESH_VERTEX / *MESH_FACE entries ("*MESH_VERTEX 0 0 0 0"): a bound on how many
// the bytes left can hold, so that a count in the file never reserves more than that.
constexpr std::size_t kMinVertexBytes = 20;
constexpr std::size_t kMinFaceBytes = 24;

enum class Tok { End, Open, Close, Tag, String, Word };

struct Token {
  Tok kind = Tok::End;
  std::string_view text;  // for End: empty, at the end of the text
};

struct Vertex {
  std::int64_t index;
  Vec3 position;
  const char* where;
};
struct Face {
  std::int64_t number;
  std::int64_t corners[3];
  const char* where;
};

class AseParser {
 public:
  explicit AseParser(std::string_view text) : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()) {}

  TriMesh parse(ReadInfo& info) {
    const Token header = next();
    if (header.kind != Tok::Tag || header.text != "*3DSMAX_ASCIIEXPORT") {
      if (header.kind == Tok::End) fail("no *3DSMAX_ASCIIEXPORT header");
      fail_at(begin_, header.text.data(), "expected the header *3DSMAX_ASCIIEXPORT, found " + quote(header.text));
    }
    items(nullptr, 0);
    if (objects_with_faces_ == 0) {
      fail("no faces: " + std::to_string(objects_) + " *GEOMOBJECT blocks, none with a *MESH_FACE");
    }
    info.meshes_merged = objects_with_faces_;
    if (objects_with_faces_ > 1) info.notes.push_back("merged " + std::to_string(objects_with_faces_) + " objects");
    if (const int skipped = objects_ - objects_with_faces_; skipped > 0) {
      info.notes.push_back("skipped " + std::to_string(skipped) + (skipped == 1 ? " object" : " objects") +
                           " without faces");
    }
    // As for Assimp's formats: parts meet at coincident vertices, and each part lists its own.
    info.welded_vertices += weld_vertices(mesh_, 0.0).merged_vertices;
    return std::move(mesh_);
  }

 private:
  // ---- lexing: blanks and newlines separate; strings are "..." without escapes (paths end in '\') ----
  Token peek() {
    p_ = skip_spaces(p_, end_);
    if (p_ == end_) return {Tok::End, {end_, 0}};
    if (*p_ == '{') return {Tok::Open, {p_, 1}};
    if (*p_ == '}') return {Tok::Close, {p_, 1}};
    if (*p_ == '"') {
      const char* q = p_ + 1;
      while (q != end_ && *q != '"') ++q;
      if (q == end_) fail_at(begin_, p_, "unterminated string");
      return {Tok::String, {p_, static_cast<std::size_t>(q + 1 - p_)}};
    }
    const char* q = p_;
    while (q != end_ && !is_space(*q) && *q != '{' && *q != '}' && *q != '"') ++q;
    return {*p_ == '*' ? Tok::Tag : Tok::Word, {p_, static_cast<std::size_t>(q - p_)}};
  }
  Token next() {
    const Token t = peek();
    p_ += t.text.size();
    return t;
  }
  [[noreturn]] void truncated(const Token& tag) const {
    fail_at(begin_, tag.text.data(), "truncated: the " + quote(tag.text) + " block is not closed");
  }

  // Consumes the words and strings after a tag. True when a block follows (its '{' consumed).
  bool rest_of_tag() {
    for (;;) {
      const Token t = peek();
      if (t.kind == Tok::Word || t.kind == Tok::String) {
        next();
        continue;
      }
      if (t.kind != Tok::Open) return false;
      next();
      return true;
    }
  }
  // Skips a block whose '{' is consumed, to its matching '}'.
  void skip_block(const Token& tag) {
    for (long level = 1; level > 0;) {
      const Token t = next();
      if (t.kind == Tok::End) truncated(tag);
      if (t.kind == Tok::Open) ++level;
      if (t.kind == Tok::Close) --level;
    }
  }
  // A tag this reader does not need: its values, and its block if it has one.
  void skip_tag(const Token& tag) {
    if (rest_of_tag()) skip_block(tag);
  }

  // The top level (group == nullptr) or a *GROUP block's body: objects, groups, other blocks.
  void items(const Token* group, int depth) {
    if (depth > kMaxDepth) fail_at(begin_, group->text.data(), "groups nested deeper than 256 levels");
    for (;;) {
      const Token t = next();
      switch (t.kind) {
        case Tok::End:
          if (group != nullptr) truncated(*group);
          return;
        case Tok::Close:
          if (group == nullptr) fail_at(begin_, t.text.data(), "unbalanced '}'");
          return;
        case Tok::Open:
          skip_block(t);
          break;
        case Tok::Word:
        case Tok::String:
          break;  // stray values, as everywhere else: not needed
        case Tok::Tag:
          if (!rest_of_tag()) break;
          if (t.text == "*GEOMOBJECT") {
            object(t);
          } else if (t.text == "*GROUP") {
            items(&t, depth + 1);
          } else {
            skip_block(t);
          }
          break;
      }
    }
  }

  void object(const Token& tag) {
    ++objects_;
    bool has_faces = false;
    for (;;) {
      const Token t = next();
      if (t.kind == Tok::End) truncated(tag);
      if (t.kind == Tok::Close) break;
      if (t.kind == Tok::Open) {
        skip_block(t);
      } else if (t.kind == Tok::Tag && t.text == "*MESH") {
        if (!rest_of_tag()) fail_at(begin_, t.text.data(), "*MESH without a block");
        has_faces |= mesh(t);
      } else if (t.kind == Tok::Tag) {
        skip_tag(t);
      }
    }
    objects_with_faces_ += has_faces ? 1 : 0;
  }

  // A *MESH block (its '{' consumed): appended to mesh_. True when it has faces.
  bool mesh(const Token& tag) {
    std::optional<std::int64_t> num_vertices, num_faces;
    const char* num_vertices_at = nullptr;
    const char* num_faces_at = nullptr;
    std::vector<Vertex> vertices;
    std::vector<Face> faces;
    bool vertex_list = false;
    for (;;) {
      const Token t = next();
      if (t.kind == Tok::End) truncated(tag);
      if (t.kind == Tok::Close) break;
      if (t.kind == Tok::Open) {
        skip_block(t);
      } else if (t.text == "*MESH_NUMVERTEX") {
        num_vertices_at = t.text.data();
        num_vertices = count("*MESH_NUMVERTEX");
      } else if (t.text == "*MESH_NUMFACES") {
        num_faces_at = t.text.data();
        num_faces = count("*MESH_NUMFACES");
      } else if (t.text == "*MESH_VERTEX_LIST" && !vertex_list) {
        if (!rest_of_tag()) fail_at(begin_, t.text.data(), "*MESH_VERTEX_LIST without a block");
        vertex_list = true;
        vertices.reserve(reserve_for(num_vertices, kMinVertexBytes));
        list(t, "*MESH_VERTEX", [&](const char* where) { vertices.push_back(vertex(where)); });
      } else if (t.text == "*MESH_FACE_LIST" && faces.empty()) {
        if (!rest_of_tag()) fail_at(begin_, t.text.data(), "*MESH_FACE_LIST without a block");
        faces.reserve(reserve_for(num_faces, kMinFaceBytes));
        list(t, "*MESH_FACE", [&](const char* where) { faces.push_back(face(where)); });
      } else if (t.kind == Tok::Tag) {
        skip_tag(t);
      }
    }
    if (num_vertices && *num_vertices != static_cast<std::int64_t>(vertices.size())) {
      fail_at(begin_, num_vertices_at,
              "*MESH_NUMVERTEX says " + std::to_string(*num_vertices) + " but " + std::to_string(vertices.size()) +
                  " *MESH_VERTEX entries follow");
    }
    if (num_faces && *num_faces != static_cast<std::int64_t>(faces.size())) {
      fail_at(begin_, num_faces_at,
              "*MESH_NUMFACES says " + std::to_string(*num_faces) + " but " + std::to_string(faces.size()) +
                  " *MESH_FACE entries follow");
    }
    if (faces.empty()) return false;
    append(vertices, faces);
    return true;
  }

  // The entries of a list block (its '{' consumed); other tags inside it (a face's
  // *MESH_SMOOTHING, *MESH_MTLID) are skipped.
  template <class Entry>
  void list(const Token& tag, std::string_view entry_tag, Entry&& entry) {
    for (;;) {
      const Token t = next();
      if (t.kind == Tok::End) truncated(tag);
      if (t.kind == Tok::Close) return;
      if (t.kind == Tok::Open) {
        skip_block(t);
      } else if (t.kind == Tok::Tag && t.text == entry_tag) {
        entry(t.text.data());
      } else if (t.kind == Tok::Tag) {
        skip_tag(t);
      }
    }
  }

  std::size_t reserve_for(std::optional<std::int64_t> declared, std::size_t min_entry_bytes) const {
    const std::size_t fits = static_cast<std::size_t>(end_ - p_) / min_entry_bytes;
    return declared ? std::min(static_cast<std::size_t>(*declared), fits) : 0;
  }

  // ---- values ----
  std::int64_t integer(const char* what) {
    p_ = skip_spaces(p_, end_);
    std::int64_t v = 0;
    const char* q = parse_int64(p_, end_, v);
    if (q == nullptr) {
      if (p_ == end_) fail(std::string("truncated: file ends where ") + what + " was expected");
      fail_at(begin_, p_, std::string("expected ") + what + ", found " + quote(token_at(p_, end_)));
    }
    p_ = q;
    return v;
  }
  std::int64_t count(const char* tag) {
    const char* at = skip_spaces(p_, end_);
    const std::int64_t n = integer("a count");
    if (n < 0 || n > INT_MAX || !at_word_end()) {
      fail_at(begin_, at, std::string(tag) + " expects a count, found " + quote(token_at(at, end_)));
    }
    return n;
  }
  bool at_word_end() const { return p_ == end_ || is_space(*p_) || *p_ == '{' || *p_ == '}'; }
  double coordinate() {
    p_ = skip_spaces(p_, end_);
    double x = 0;
    const char* q = parse_double(p_, end_, x);
    if (q == nullptr || !(q == end_ || is_space(*q) || *q == '}')) {
      if (p_ == end_) fail("truncated: file ends where a coordinate was expected");
      fail_at(begin_, p_, "expected a coordinate, found " + quote(token_at(p_, end_)));
    }
    p_ = q;
    return x;
  }
  // ':' after a face number or a corner label, with or without blanks before it.
  void colon(const char* after) {
    p_ = skip_spaces(p_, end_);
    if (p_ == end_) fail("truncated: file ends inside a *MESH_FACE");
    if (*p_ != ':') fail_at(begin_, p_, std::string("expected ':' after ") + after);
    ++p_;
  }

  // "*MESH_VERTEX i x y z"
  Vertex vertex(const char* where) {
    const char* number = skip_spaces(p_, end_);
    Vertex v{integer("a vertex number"), {}, where};
    if (!at_word_end()) fail_at(begin_, number, "expected a vertex number, found " + quote(token_at(number, end_)));
    const double x = coordinate(), y = coordinate(), z = coordinate();
    v.position = {x, z, -y};  // 3ds Max's z-up turned y-up, as Assimp does: a rotation, orientation kept
    return v;
  }
  // "*MESH_FACE i: A: a B: b C: c" (edge visibility, smoothing groups and material follow)
  Face face(const char* where) {
    Face f{integer("a face number"), {}, where};
    colon("the face number");
    static constexpr char kLabels[3] = {'A', 'B', 'C'};
    for (int k = 0; k < 3; ++k) {
      p_ = skip_spaces(p_, end_);
      if (p_ == end_) fail("truncated: file ends inside a *MESH_FACE");
      if (*p_ != kLabels[k]) {
        fail_at(begin_, p_,
                std::string("expected '") + kLabels[k] + ":' in the face, found " + quote(token_at(p_, end_)));
      }
      ++p_;
      colon(k == 0 ? "A" : k == 1 ? "B" : "C");
      f.corners[k] = integer("a vertex index");
    }
    return f;
  }

  // Places the vertices by their numbers, checks the faces, appends both to mesh_.
  void append(const std::vector<Vertex>& vertices, const std::vector<Face>& faces) {
    const auto n = static_cast<std::int64_t>(vertices.size());
    const std::size_t base = mesh_.positions.size();
    if (base + vertices.size() > static_cast<std::size_t>(INT_MAX)) fail("more than 2^31 vertices");
    mesh_.positions.resize(base + vertices.size());
    std::vector<bool> seen(vertices.size(), false);
    for (const Vertex& v : vertices) {
      if (v.index < 0 || v.index >= n) {
        fail_at(begin_, v.where, "vertex number " + std::to_string(v.index) + " of " + std::to_string(n));
      }
      if (seen[static_cast<std::size_t>(v.index)]) {
        fail_at(begin_, v.where, "vertex number " + std::to_string(v.index) + " given twice");
      }
      seen[static_cast<std::size_t>(v.index)] = true;
      mesh_.positions[base + static_cast<std::size_t>(v.index)] = v.position;
    }
    mesh_.triangles.reserve(mesh_.triangles.size() + faces.size());
    for (const Face& f : faces) {
      for (const std::int64_t c : f.corners) {
        if (c < 0 || c >= n) {
          fail_at(begin_, f.where,
                  "face " + std::to_string(f.number) + " references vertex " + std::to_string(c) + " of " +
                      std::to_string(n));
        }
      }
      const int b = static_cast<int>(base);
      mesh_.triangles.push_back(
          {b + static_cast<int>(f.corners[0]), b + static_cast<int>(f.corners[1]), b + static_cast<int>(f.corners[2])});
    }
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  TriMesh mesh_;
  int objects_ = 0;
  int objects_with_faces_ = 0;
};

}  // namespace

TriMesh read_ase(std::string_view bytes, ReadInfo& info) {
  std::string storage;
  const std::string_view text = decode_text(bytes, storage);
  info.format = "ase";
  return AseParser(text).parse(info);
}

}  // namespace mm::detail
