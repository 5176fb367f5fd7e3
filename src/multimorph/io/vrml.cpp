// VRML 97 (#VRML V2.0): every IndexedFaceSet reachable through Group / Transform / Anchor /
// Billboard / Collision / Switch (its whichChoice) / LOD (its first level) / Shape, with the
// Transform fields applied (T C R SR S -SR -C, ISO/IEC 14772 6.52). DEF/USE instancing is
// honoured; PROTO, ROUTE, scripts and all other nodes are parsed and ignored.
#include <Eigen/Geometry>
#include <climits>
#include <deque>
#include <unordered_map>

#include "multimorph/core/weld.h"
#include "multimorph/io/detail/readers.h"
#include "multimorph/io/detail/text.h"

namespace mm::detail {
namespace {

constexpr int kMaxDepth = 256;

enum class Kind { Other, Group, Transform, Switch, Lod, Shape, FaceSet, Coordinate };

struct Node {
  Kind kind = Kind::Other;
  std::vector<const Node*> children;  // grouping nodes: children / choice / level
  const Node* geometry = nullptr;     // Shape
  const Node* coord = nullptr;        // IndexedFaceSet
  std::vector<int> coord_index;       // IndexedFaceSet
  bool ccw = true;                    // IndexedFaceSet
  std::vector<Vec3> points;           // Coordinate
  int which_choice = -1;              // Switch
  Vec3 translation = Vec3::Zero(), center = Vec3::Zero(), scale = Vec3::Ones();
  Eigen::Vector4d rotation{0, 0, 1, 0}, scale_orientation{0, 0, 1, 0};
};

Kind kind_of(std::string_view type) {
  if (type == "Group" || type == "Anchor" || type == "Billboard" || type == "Collision") return Kind::Group;
  if (type == "Transform") return Kind::Transform;
  if (type == "Switch") return Kind::Switch;
  if (type == "LOD") return Kind::Lod;
  if (type == "Shape") return Kind::Shape;
  if (type == "IndexedFaceSet") return Kind::FaceSet;
  if (type == "Coordinate") return Kind::Coordinate;
  return Kind::Other;
}

enum class Tok { End, OpenBrace, CloseBrace, OpenBracket, CloseBracket, String, Word };

struct Token {
  Tok kind = Tok::End;
  std::string_view text;
};

class Parser {
 public:
  explicit Parser(std::string_view text) : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()) {}

  std::vector<const Node*> parse_file() {
    std::vector<const Node*> roots;
    for (;;) {
      const Token t = peek();
      if (t.kind == Tok::End) break;
      if (t.kind == Tok::Word && statement(t.text)) continue;
      if (const Node* n = node_value(0)) roots.push_back(n);
    }
    return roots;
  }

 private:
  // ---- lexing: whitespace and commas separate, '#' comments to the end of the line ----
  void skip_gaps() {
    for (;;) {
      while (p_ != end_ && (is_space(*p_) || *p_ == ',')) ++p_;
      if (p_ == end_ || *p_ != '#') return;
      while (p_ != end_ && *p_ != '\n') ++p_;
    }
  }
  Token peek() {
    skip_gaps();
    if (p_ == end_) return {};
    switch (*p_) {
      case '{': return {Tok::OpenBrace, {p_, 1}};
      case '}': return {Tok::CloseBrace, {p_, 1}};
      case '[': return {Tok::OpenBracket, {p_, 1}};
      case ']': return {Tok::CloseBracket, {p_, 1}};
      case '"': {
        const char* q = p_ + 1;
        while (q != end_ && *q != '"') q += (*q == '\\' && q + 1 != end_) ? 2 : 1;
        if (q == end_) fail_at(begin_, p_, "unterminated string");
        return {Tok::String, {p_, static_cast<std::size_t>(q + 1 - p_)}};
      }
      default: break;
    }
    const char* q = p_;
    while (q != end_ && !is_space(*q) && *q != ',' && *q != '#' && *q != '"' && *q != '{' && *q != '}' &&
           *q != '[' && *q != ']') {
      ++q;
    }
    return {Tok::Word, {p_, static_cast<std::size_t>(q - p_)}};
  }
  Token next() {
    const Token t = peek();
    p_ += t.text.size();
    return t;
  }
  [[noreturn]] void unexpected(const Token& t, const char* expected) const {
    if (t.kind == Tok::End) fail(std::string("truncated: file ends where ") + expected + " was expected");
    fail_at(begin_, t.text.data(), std::string("expected ") + expected + ", found " + quote(t.text));
  }
  void expect(Tok kind, const char* what) {
    const Token t = next();
    if (t.kind != kind) unexpected(t, what);
  }
  std::string_view word(const char* what) {
    const Token t = next();
    if (t.kind != Tok::Word) unexpected(t, what);
    return t.text;
  }
  static void check_depth(int depth) {
    if (depth > kMaxDepth) fail("nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }

  // PROTO, EXTERNPROTO and ROUTE, at the top level or inside a node body. True when consumed.
  bool statement(std::string_view w) {
    if (w == "ROUTE") {
      next();
      word("a ROUTE source");
      word("TO");
      word("a ROUTE target");
    } else if (w == "PROTO") {
      next();
      word("a PROTO name");
      skip_balanced(Tok::OpenBracket, Tok::CloseBracket);
      skip_balanced(Tok::OpenBrace, Tok::CloseBrace);
    } else if (w == "EXTERNPROTO") {
      next();
      word("an EXTERNPROTO name");
      skip_balanced(Tok::OpenBracket, Tok::CloseBracket);
      if (peek().kind == Tok::OpenBracket) {
        skip_balanced(Tok::OpenBracket, Tok::CloseBracket);
      } else {
        expect(Tok::String, "an EXTERNPROTO url");
      }
    } else {
      return false;
    }
    return true;
  }
  void skip_balanced(Tok open, Tok close) {
    expect(open, open == Tok::OpenBracket ? "'['" : "'{'");
    for (int level = 1; level > 0;) {
      const Token t = next();
      if (t.kind == Tok::End) fail("truncated: unbalanced brackets");
      if (t.kind == open) ++level;
      if (t.kind == close) --level;
    }
  }

  // ---- nodes ----
  // An SFNode value: NULL, USE name, [DEF name] Type { body }. Returns nullptr for NULL.
  const Node* node_value(int depth) {
    check_depth(depth);
    std::string_view w = word("a node");
    if (w == "NULL") return nullptr;
    if (w == "USE") {
      const std::string_view name = word("a name after USE");
      const auto it = defs_.find(std::string(name));
      if (it == defs_.end()) fail_at(begin_, name.data(), "USE of undefined name " + quote(name));
      return it->second;
    }
    std::string_view def_name;
    if (w == "DEF") {
      def_name = word("a name after DEF");
      w = word("a node type");
    }
    Node& node = nodes_.emplace_back();
    node.kind = kind_of(w);
    expect(Tok::OpenBrace, "'{'");
    for (;;) {
      const Token t = next();
      if (t.kind == Tok::CloseBrace) break;
      if (t.kind != Tok::Word) unexpected(t, "a field name or '}'");
      p_ -= t.text.size();
      if (statement(t.text)) continue;
      p_ += t.text.size();
      field(node, t.text, depth + 1);
    }
    // Bound after the body: a node cannot USE itself, so the scene graph has no cycles.
    if (!def_name.empty()) defs_[std::string(def_name)] = &node;
    return &node;
  }

  // Appends an MFNode value ([ nodes ] or one node) to `out`.
  void nodes_value(std::vector<const Node*>& out, int depth) {
    if (peek().kind != Tok::OpenBracket) {
      if (const Node* n = node_value(depth)) out.push_back(n);
      return;
    }
    next();
    while (peek().kind != Tok::CloseBracket) {
      if (peek().kind == Tok::End) unexpected(peek(), "']'");
      if (const Node* n = node_value(depth)) out.push_back(n);
    }
    next();
  }

  void field(Node& node, std::string_view name, int depth) {
    check_depth(depth);
    if (name == "field" || name == "exposedField") {  // Script interface: type, name, value
      word("a field type");
      word("a field name");
      return skip_value(depth);
    }
    if (name == "eventIn" || name == "eventOut") {
      word("an event type");
      word("an event name");
      if (peek().kind == Tok::Word && peek().text == "IS") {
        next();
        word("a name after IS");
      }
      return;
    }
    switch (node.kind) {
      case Kind::Group:
      case Kind::Transform:
      case Kind::Switch:
      case Kind::Lod:
        if (name == "children" || (node.kind == Kind::Switch && name == "choice") ||
            (node.kind == Kind::Lod && name == "level")) {
          return nodes_value(node.children, depth);
        }
        if (node.kind == Kind::Switch && name == "whichChoice") {
          node.which_choice = static_cast<int>(integer());
          return;
        }
        if (node.kind == Kind::Transform) {
          if (name == "translation") return vec3(node.translation);
          if (name == "center") return vec3(node.center);
          if (name == "scale") return vec3(node.scale);
          if (name == "rotation") return vec4(node.rotation);
          if (name == "scaleOrientation") return vec4(node.scale_orientation);
        }
        break;
      case Kind::Shape:
        if (name == "geometry") {
          node.geometry = node_value(depth);
          return;
        }
        break;
      case Kind::FaceSet:
        if (name == "coord") {
          node.coord = node_value(depth);
          return;
        }
        if (name == "coordIndex") return integers(node.coord_index);
        if (name == "ccw") {
          node.ccw = boolean();
          return;
        }
        break;
      case Kind::Coordinate:
        if (name == "point") return points(node.points);
        break;
      case Kind::Other: break;
    }
    skip_value(depth);
  }

  // Any field value of a type this reader does not interpret; nodes in it are still parsed
  // (their DEF names may be USEd later).
  void skip_value(int depth) {
    check_depth(depth);
    const Token t = peek();
    switch (t.kind) {
      case Tok::OpenBracket:
        next();
        for (;;) {
          const Token e = peek();
          if (e.kind == Tok::CloseBracket) break;
          if (e.kind == Tok::End) unexpected(e, "']'");
          if (e.kind == Tok::OpenBracket) {
            skip_value(depth + 1);
          } else if (e.kind == Tok::Word && starts_node(e.text)) {
            node_value(depth + 1);
          } else if (e.kind == Tok::String || e.kind == Tok::Word) {
            next();
          } else {
            unexpected(e, "a value or ']'");
          }
        }
        next();
        return;
      case Tok::String: next(); return;
      case Tok::Word:
        if (starts_node(t.text)) {
          node_value(depth + 1);
          return;
        }
        next();
        if (t.text == "IS") {
          word("a name after IS");
          return;
        }
        while (peek().kind == Tok::Word && is_number(peek().text)) next();  // SFVec3f, SFRotation, ...
        return;
      default: unexpected(t, "a field value");
    }
  }
  bool starts_node(std::string_view w) {
    if (w == "DEF" || w == "USE" || w == "NULL") return true;
    if (is_number(w) || w == "TRUE" || w == "FALSE" || w == "IS") return false;
    const char* saved = p_;
    next();
    const bool brace = peek().kind == Tok::OpenBrace;
    p_ = saved;
    return brace;
  }
  static bool is_number(std::string_view w) {
    double x = 0;
    const char* end = w.data() + w.size();
    return parse_double(w.data(), end, x) == end;
  }

  // ---- values ----
  double number() {
    const Token t = next();
    double x = 0;
    const char* end = t.text.data() + t.text.size();
    if (t.kind != Tok::Word || parse_double(t.text.data(), end, x) != end) unexpected(t, "a number");
    return x;
  }
  std::int64_t integer() {
    const Token t = next();
    std::int64_t v = 0;
    const char* end = t.text.data() + t.text.size();
    if (t.kind == Tok::Word && t.text.size() > 2 && t.text[0] == '0' && (t.text[1] == 'x' || t.text[1] == 'X')) {
      const auto [q, ec] = std::from_chars(t.text.data() + 2, end, v, 16);
      if (ec == std::errc() && q == end) return v;
    }
    if (t.kind != Tok::Word || parse_int64(t.text.data(), end, v) != end) unexpected(t, "an integer");
    return v;
  }
  bool boolean() {
    const Token t = next();
    if (t.kind == Tok::Word && t.text == "TRUE") return true;
    if (t.kind == Tok::Word && t.text == "FALSE") return false;
    unexpected(t, "TRUE or FALSE");
  }
  void vec3(Vec3& v) {
    for (int k = 0; k < 3; ++k) v[k] = number();
  }
  void vec4(Eigen::Vector4d& v) {
    for (int k = 0; k < 4; ++k) v[k] = number();
  }
  void integers(std::vector<int>& out) {
    out.clear();
    const auto one = [&] {
      const char* at = peek().text.data();
      const std::int64_t v = integer();
      if (v < -1 || v > INT_MAX) fail_at(begin_, at, "coordIndex " + std::to_string(v) + " is out of range");
      out.push_back(static_cast<int>(v));
    };
    if (peek().kind != Tok::OpenBracket) return one();
    next();
    while (peek().kind != Tok::CloseBracket) one();
    next();
  }
  void points(std::vector<Vec3>& out) {
    out.clear();
    if (peek().kind != Tok::OpenBracket) {
      Vec3 x;
      vec3(x);
      out.push_back(x);
      return;
    }
    next();
    while (peek().kind != Tok::CloseBracket) {
      Vec3 x;
      vec3(x);
      out.push_back(x);
    }
    next();
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  std::deque<Node> nodes_;
  std::unordered_map<std::string, const Node*> defs_;
};

Eigen::Affine3d rotation_of(const Eigen::Vector4d& r) {
  const Vec3 axis = r.head<3>();
  if (!(axis.norm() > 0.0) || !std::isfinite(r[3])) return Eigen::Affine3d::Identity();
  return Eigen::Affine3d(Eigen::AngleAxisd(r[3], axis.normalized()));
}

// Places every face set of the scene graph in world space.
class Flattener {
 public:
  explicit Flattener(std::size_t budget) : budget_(budget) {}

  void visit(const Node* node, const Eigen::Affine3d& to_world, int depth) {
    if (node == nullptr) return;
    if (depth > kMaxDepth) fail("scene graph nested deeper than " + std::to_string(kMaxDepth) + " levels");
    spend(1);
    switch (node->kind) {
      case Kind::Transform: {
        const Eigen::Affine3d so = rotation_of(node->scale_orientation);
        const Eigen::Affine3d local = Eigen::Translation3d(node->translation) * Eigen::Translation3d(node->center) *
                                      rotation_of(node->rotation) * so * Eigen::Scaling(node->scale) *
                                      so.inverse() * Eigen::Translation3d(-node->center);
        for (const Node* c : node->children) visit(c, to_world * local, depth + 1);
        break;
      }
      case Kind::Group:
        for (const Node* c : node->children) visit(c, to_world, depth + 1);
        break;
      case Kind::Switch:
        if (node->which_choice >= 0 && node->which_choice < static_cast<int>(node->children.size())) {
          visit(node->children[node->which_choice], to_world, depth + 1);
        }
        break;
      case Kind::Lod:
        if (!node->children.empty()) visit(node->children.front(), to_world, depth + 1);
        break;
      case Kind::Shape:
        if (node->geometry != nullptr && node->geometry->kind == Kind::FaceSet) add(*node->geometry, to_world);
        break;
      default: break;
    }
  }

  TriMesh mesh;
  int face_sets = 0;

 private:
  void spend(std::size_t n) {
    if (n > budget_) fail("DEF/USE instancing expands beyond what the file size allows");
    budget_ -= n;
  }

  void add(const Node& faces, const Eigen::Affine3d& to_world) {
    if (faces.coord == nullptr || faces.coord->kind != Kind::Coordinate) return;
    const std::vector<Vec3>& local = faces.coord->points;
    spend(local.size() + faces.coord_index.size());
    ++face_sets;
    const std::size_t base = mesh.positions.size();
    // Without a transform the points stay bit for bit (0 * inf would turn an infinity into NaN).
    if (to_world.matrix() == Eigen::Matrix4d::Identity()) {
      mesh.positions.insert(mesh.positions.end(), local.begin(), local.end());
    } else {
      for (const Vec3& x : local) mesh.positions.push_back(to_world * x);
    }

    // A mirroring transform turns counter-clockwise into clockwise.
    const bool flip = !faces.ccw != (to_world.linear().determinant() < 0);
    PolygonSoup soup;
    bool open = false;
    int corners = 0;
    const auto close_polygon = [&] {
      if (!open) return;
      if (flip) {
        const std::size_t start = soup.polygon_corners.size() - static_cast<std::size_t>(corners);
        std::reverse(soup.polygon_corners.begin() + static_cast<std::ptrdiff_t>(start), soup.polygon_corners.end());
      }
      soup.end_face();
      open = false;
    };
    for (const int v : faces.coord_index) {
      if (v == -1) {
        close_polygon();
        continue;
      }
      if (!open) {
        soup.begin_face();
        open = true;
        corners = 0;
      }
      soup.corner(v);
      ++corners;
    }
    close_polygon();
    try {
      append_faces(std::move(soup), std::span(mesh.positions).subspan(base), 0, static_cast<int>(base), mesh.triangles);
    } catch (const FormatError& e) {
      fail("IndexedFaceSet " + std::to_string(face_sets) + ": " + e.what());
    }
  }

  std::size_t budget_;
};

}  // namespace

TriMesh read_wrl(std::string_view bytes, ReadInfo& info) {
  std::string storage;
  const std::string_view text = decode_text(bytes, storage);
  info.format = "wrl";
  if (text.substr(0, 10) != "#VRML V2.0") {
    if (text.substr(0, 10) == "#VRML V1.0") fail("VRML 1.0 is not supported (only VRML 97, '#VRML V2.0')");
    fail("not a VRML 97 file (no '#VRML V2.0' header)");
  }
  Parser parser(text);
  const std::vector<const Node*> roots = parser.parse_file();
  // Instancing may repeat geometry, within a bound proportional to the file.
  Flattener flat(std::max<std::size_t>(std::size_t{1} << 22, 16 * text.size()));
  for (const Node* root : roots) flat.visit(root, Eigen::Affine3d::Identity(), 0);
  info.meshes_merged = flat.face_sets;
  if (flat.face_sets > 1) {
    info.notes.push_back("merged " + std::to_string(flat.face_sets) + " shapes");
    info.welded_vertices += weld_vertices(flat.mesh, 0.0).merged_vertices;
  }
  return std::move(flat.mesh);
}

}  // namespace mm::detail
