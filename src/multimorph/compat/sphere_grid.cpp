#include "multimorph/compat/sphere_grid.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <unordered_map>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

constexpr const char* kGridForms = "uv:NxM, ico:L, octa:N or adaptive:EPS[,max=V]";

// Makes every triangle counter-clockwise seen from outside (det[a,b,c] > 0). Grid triangles are
// small and well shaped, so the sign of the determinant is reliable.
void orient_outward(SphereGrid& g) {
  for (Tri& t : g.triangles)
    if (g.directions[t[0]].dot(g.directions[t[1]].cross(g.directions[t[2]])) < 0) std::swap(t[1], t[2]);
}

template <typename T>
bool parse_number(std::string_view s, T& value) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size();
}

[[noreturn]] void bad_spec(std::string_view text, const std::string& why) {
  throw InvalidInput("grid '" + std::string(text) + "': " + why + " (forms: " + kGridForms + ")");
}

}  // namespace

GridSpec parse_grid_spec(std::string_view text) {
  GridSpec spec;
  spec.name = std::string(text);
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos) bad_spec(text, "missing ':'");
  const std::string_view kind = text.substr(0, colon);
  const std::string_view args = text.substr(colon + 1);
  if (kind == "uv") {
    spec.kind = GridSpec::Kind::UV;
    const size_t x = args.find('x');
    if (x == std::string_view::npos || !parse_number(args.substr(0, x), spec.meridians) ||
        !parse_number(args.substr(x + 1), spec.parallels))
      bad_spec(text, "expected uv:NxM with integers N (meridians) and M (parallels)");
    if (spec.meridians < 3 || spec.parallels < 1) bad_spec(text, "needs N >= 3 meridians and M >= 1 parallels");
    if (static_cast<double>(spec.meridians) * spec.parallels + 2 > kMaxGridVertices)
      bad_spec(text, "more than the limit of 50,000,000 grid vertices");
  } else if (kind == "ico") {
    spec.kind = GridSpec::Kind::Ico;
    if (!parse_number(args, spec.level) || spec.level < 0 || spec.level > 11)
      bad_spec(text, "expected ico:L with 0 <= L <= 11");
  } else if (kind == "octa") {
    spec.kind = GridSpec::Kind::Octa;
    if (!parse_number(args, spec.size) || spec.size < 2 || spec.size % 2 != 0 || spec.size > 7070)
      bad_spec(text,
               "expected octa:N with N even, 2 <= N <= 7070 (N² + 2 within the limit of 50,000,000 grid vertices)");
  } else if (kind == "adaptive") {
    spec.kind = GridSpec::Kind::Adaptive;
    std::string_view eps = args;
    const size_t comma = args.find(',');
    if (comma != std::string_view::npos) {
      eps = args.substr(0, comma);
      const std::string_view opt = args.substr(comma + 1);
      if (opt.substr(0, 4) != "max=" || !parse_number(opt.substr(4), spec.max_vertices) || spec.max_vertices < 12 ||
          spec.max_vertices > kMaxGridVertices)
        bad_spec(text, "expected adaptive:EPS,max=V with 12 <= V <= 50,000,000 (the grid limit)");
    }
    if (!parse_number(eps, spec.epsilon) || !(spec.epsilon > 0.0) || spec.epsilon >= 1.0)
      bad_spec(text, "expected adaptive:EPS with 0 < EPS < 1 (a fraction of the bounding-box diagonal)");
  } else {
    bad_spec(text, "unknown grid kind '" + std::string(kind) + "'");
  }
  return spec;
}

SphereGrid uv_grid(int meridians, int parallels) {
  if (meridians < 3 || parallels < 1) throw InvalidInput("uv grid needs >= 3 meridians and >= 1 parallel");
  SphereGrid g;
  g.name = "uv:" + std::to_string(meridians) + "x" + std::to_string(parallels);
  const int n = meridians;
  g.directions.push_back({0, 0, 1});
  for (int j = 0; j < parallels; ++j) {
    const double theta = std::numbers::pi * (j + 1) / (parallels + 1);
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * std::numbers::pi * i / n;
      g.directions.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  const int south = static_cast<int>(g.directions.size());
  g.directions.push_back({0, 0, -1});
  auto ring = [n](int j, int i) { return 1 + j * n + (i % n); };
  for (int i = 0; i < n; ++i) g.triangles.push_back({0, ring(0, i), ring(0, i + 1)});
  for (int j = 0; j + 1 < parallels; ++j)
    for (int i = 0; i < n; ++i) {
      g.triangles.push_back({ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)});
      g.triangles.push_back({ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)});
    }
  for (int i = 0; i < n; ++i) g.triangles.push_back({south, ring(parallels - 1, i + 1), ring(parallels - 1, i)});
  orient_outward(g);
  return g;
}

SphereGrid ico_grid(int level) {
  if (level < 0 || level > 11) throw InvalidInput("ico grid level must be in [0, 11]");
  SphereGrid g;
  g.name = "ico:" + std::to_string(level);
  const double phi = std::numbers::phi;
  for (double a : {-1.0, 1.0})
    for (double b : {-phi, phi}) {
      g.directions.push_back(Vec3(0, a, b).normalized());
      g.directions.push_back(Vec3(a, b, 0).normalized());
      g.directions.push_back(Vec3(b, 0, a).normalized());
    }
  // Faces: the triples of mutually adjacent vertices (the shortest distance), oriented below.
  double shortest = 1e9;
  for (int i = 0; i < 12; ++i)
    for (int j = i + 1; j < 12; ++j) shortest = std::min(shortest, (g.directions[i] - g.directions[j]).norm());
  auto adjacent = [&](int i, int j) { return (g.directions[i] - g.directions[j]).norm() < shortest * 1.01; };
  for (int i = 0; i < 12; ++i)
    for (int j = i + 1; j < 12; ++j)
      for (int k = j + 1; k < 12; ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) g.triangles.push_back({i, j, k});
  orient_outward(g);

  for (int l = 0; l < level; ++l) {
    std::unordered_map<std::uint64_t, int> midpoint;
    midpoint.reserve(g.triangles.size() * 2);
    auto mid = [&](int a, int b) {
      const std::uint64_t key =
          static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint32_t>(std::max(a, b));
      auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(g.directions.size()));
      if (inserted) g.directions.push_back((g.directions[a] + g.directions[b]).normalized());
      return it->second;
    };
    std::vector<Tri> finer;
    finer.reserve(4 * g.triangles.size());
    for (const Tri& t : g.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({ab, t[1], bc});
      finer.push_back({ca, bc, t[2]});
      finer.push_back({ab, bc, ca});
    }
    g.triangles = std::move(finer);
  }
  return g;
}

SphereGrid octa_grid(int n) {
  if (n < 2 || n % 2 != 0) throw InvalidInput("octa grid size must be even and >= 2");
  SphereGrid g;
  g.name = "octa:" + std::to_string(n);
  // Integer image coordinates U, V in [-n, n] (step 2); the octahedron point scaled by n.
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](int i, int j) {
    const int u = 2 * i - n, v = 2 * j - n;
    std::array<int, 3> p;
    if (std::abs(u) + std::abs(v) <= n) {
      p = {u, v, n - std::abs(u) - std::abs(v)};
    } else {  // the folded corners of the square: the lower half of the octahedron
      p = {(u > 0 ? 1 : -1) * (n - std::abs(v)), (v > 0 ? 1 : -1) * (n - std::abs(u)), n - std::abs(u) - std::abs(v)};
    }
    auto [it, inserted] = index.try_emplace(p, static_cast<int>(g.directions.size()));
    if (inserted) g.directions.push_back(Vec3(p[0], p[1], p[2]).normalized());
    return it->second;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      // Split along the octahedron's edges: in quadrant (su, sv) they run along su*U + sv*V = const.
      const int su = 2 * i + 1 - n > 0 ? 1 : -1, sv = 2 * j + 1 - n > 0 ? 1 : -1;
      if (su * sv > 0) {
        g.triangles.push_back({a, b, d});
        g.triangles.push_back({b, c, d});
      } else {
        g.triangles.push_back({a, b, c});
        g.triangles.push_back({a, c, d});
      }
    }
  orient_outward(g);
  return g;
}

SphereGrid make_grid(const GridSpec& spec) {
  switch (spec.kind) {
    case GridSpec::Kind::UV:
      return uv_grid(spec.meridians, spec.parallels);
    case GridSpec::Kind::Ico:
      return ico_grid(spec.level);
    case GridSpec::Kind::Octa:
      return octa_grid(spec.size);
    case GridSpec::Kind::Adaptive:
      break;
  }
  throw InvalidInput("grid '" + spec.name + "' is adaptive: it is built from the inputs (adaptive_grid)");
}

std::vector<int> place_grid_vertices(SphereGrid& grid, const std::vector<Vec3>& points) {
  std::vector<Vec3>& d = grid.directions;
  std::vector<Tri>& tris = grid.triangles;
  std::vector<std::vector<int>> faces_at(d.size());
  for (int f = 0; f < static_cast<int>(tris.size()); ++f)
    for (int x : tris[f]) faces_at[x].push_back(f);
  std::vector<char> taken(d.size(), 0);
  const auto positive_at = [&](int v) {
    for (int f : faces_at[v])
      if (orientation_on_sphere(d[tris[f][0]], d[tris[f][1]], d[tris[f][2]]) <= 0) return false;
    return true;
  };
  const auto add_face = [&](const Tri& t) {
    for (int x : t) faces_at[x].push_back(static_cast<int>(tris.size()));
    tris.push_back(t);
  };
  const auto replace_face = [&](int f, const Tri& t) {  // t keeps two of f's corners and adds the new vertex
    for (int x : tris[f]) {
      auto& at = faces_at[x];
      if (std::find(t.begin(), t.end(), x) == t.end()) at.erase(std::find(at.begin(), at.end(), f));
    }
    tris[f] = t;
    faces_at[t[0]].push_back(f), faces_at[t[1]].push_back(f), faces_at[t[2]].push_back(f);
    for (int x : t) {  // each corner once
      auto& at = faces_at[x];
      std::sort(at.begin(), at.end());
      at.erase(std::unique(at.begin(), at.end()), at.end());
    }
  };

  std::vector<int> out;
  for (size_t k = 0; k < points.size(); ++k) {
    const Vec3& p = points[k];
    for (size_t j = 0; j < k; ++j)
      if (points[j] == p)
        throw InvalidInput("grid vertices: points " + std::to_string(j + 1) + " and " + std::to_string(k + 1) +
                           " coincide");
    int face = -1;  // the triangle that holds p (on its boundary counts)
    for (int f = 0; f < static_cast<int>(tris.size()) && face < 0; ++f) {
      const Tri& t = tris[f];
      if (d[t[0]].dot(p) < 0) continue;  // far away: a grid triangle is much smaller than a hemisphere
      if (orientation_on_sphere(d[t[0]], d[t[1]], p) >= 0 && orientation_on_sphere(d[t[1]], d[t[2]], p) >= 0 &&
          orientation_on_sphere(d[t[2]], d[t[0]], p) >= 0)
        face = f;
    }
    if (face < 0) throw InvalidInput("grid vertices: no grid triangle holds a point (not a valid grid)");
    Tri t = tris[face];
    std::array<int, 3> order = {0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return (d[t[a]] - p).norm() < (d[t[b]] - p).norm(); });
    int placed = -1;
    for (int slot : order) {
      const int v = t[slot];
      if (taken[v]) continue;
      const Vec3 before = d[v];
      d[v] = p;
      if (positive_at(v)) {
        placed = v;
        break;
      }
      d[v] = before;
    }
    if (placed < 0) {  // split: a new vertex at p
      placed = static_cast<int>(d.size());
      d.push_back(p);
      faces_at.emplace_back();
      taken.push_back(0);
      int on_edge = -1;  // the corner opposite the edge p lies on
      for (int c = 0; c < 3; ++c)
        if (orientation_on_sphere(d[t[(c + 1) % 3]], d[t[(c + 2) % 3]], p) == 0) on_edge = c;
      if (on_edge < 0) {
        replace_face(face, {t[0], t[1], placed});
        add_face({t[1], t[2], placed});
        add_face({t[2], t[0], placed});
      } else {
        const int e0 = t[(on_edge + 1) % 3], e1 = t[(on_edge + 2) % 3];
        int across = -1, opposite = -1;
        for (int f : faces_at[e0])
          for (int c = 0; c < 3; ++c)
            if (f != face && tris[f][c] == e1 && tris[f][(c + 1) % 3] == e0)
              across = f, opposite = tris[f][(c + 2) % 3];
        replace_face(face, {t[on_edge], e0, placed});
        add_face({t[on_edge], placed, e1});
        replace_face(across, {e1, placed, opposite});
        add_face({placed, e0, opposite});
      }
    }
    taken[placed] = 1;
    out.push_back(placed);
  }
  return out;
}

}  // namespace mm
