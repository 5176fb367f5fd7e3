#include "multimorph/shapes/generators.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <utility>

namespace mm {

namespace {


// Pushes the two triangles of the counter-clockwise quad a b c d, split along its shorter
// diagonal (the split with the larger smallest angle for near-rectangular cells).
void add_quad_split(std::vector<Tri>& tris, const std::vector<Vec3>& pos, int a, int b, int c, int d) {
  if ((pos[a] - pos[c]).squaredNorm() <= (pos[b] - pos[d]).squaredNorm()) {
    tris.push_back({a, b, c});
    tris.push_back({a, c, d});
  } else {
    tris.push_back({a, b, d});
    tris.push_back({b, c, d});
  }
}

// Centripetal Catmull-Rom (Barry-Goldman) on the segment p1 -> p2, u in [0, 1]; centripetal
// knots never loop or cusp inside a segment.
Vec2 catmull_rom(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3, double u) {
  const auto knot = [](const Vec2& a, const Vec2& b) { return std::max(std::sqrt((b - a).norm()), 1e-12); };
  const double t0 = 0.0;
  const double t1 = t0 + knot(p0, p1);
  const double t2 = t1 + knot(p1, p2);
  const double t3 = t2 + knot(p2, p3);
  const double t = t1 + u * (t2 - t1);
  const Vec2 a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
  const Vec2 a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
  const Vec2 a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
  const Vec2 b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
  const Vec2 b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
  return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

// Dense arc-length table of a curve over t in [0, 1].
struct ArcTable {
  std::vector<double> t;
  std::vector<double> s;  // cumulative length at t
  [[nodiscard]] double length() const { return s.back(); }
  //! Parameter at arc length `len` (linear between the dense samples).
  [[nodiscard]] double param_at(double len) const {
    const auto it = std::lower_bound(s.begin(), s.end(), len);
    if (it == s.begin()) return t.front();
    if (it == s.end()) return t.back();
    const size_t k = static_cast<size_t>(it - s.begin());
    const double w = (s[k] > s[k - 1]) ? (len - s[k - 1]) / (s[k] - s[k - 1]) : 0.0;
    return t[k - 1] + w * (t[k] - t[k - 1]);
  }
};

template <class Curve>
ArcTable arc_table(const Curve& curve, int samples) {
  ArcTable table;
  table.t.resize(samples + 1);
  table.s.resize(samples + 1);
  auto prev = curve(0.0);
  table.t[0] = 0.0;
  table.s[0] = 0.0;
  for (int k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) / samples;
    const auto p = curve(t);
    table.t[k] = t;
    table.s[k] = table.s[k - 1] + (p - prev).norm();
    prev = p;
  }
  return table;
}

// Zips ring A (vertices a0 + i) to ring B (b0 + j) in order of angle; the first pair (A0, B0)
// and the phases are within one segment of angle 0. Triangles follow the orientation of the
// quad (A_i, A_i+1, B_j+1, B_j).
void zip_rings(std::vector<Tri>& tris, const std::vector<Vec3>& pos, int a0, const Ring& ra, int b0,
               const Ring& rb) {
  const int na = ra.segments;
  const int nb = rb.segments;
  const auto angle_a = [&](int i) { return ra.phase + 2.0 * std::numbers::pi * i / na; };
  const auto angle_b = [&](int j) { return rb.phase + 2.0 * std::numbers::pi * j / nb; };
  int i = 0;
  int j = 0;
  while (i < na || j < nb) {
    const int ai = a0 + i % na;
    const int ai1 = a0 + (i + 1) % na;
    const int bj = b0 + j % nb;
    const int bj1 = b0 + (j + 1) % nb;
    bool advance_a;
    if (i == na) {
      advance_a = false;
    } else if (j == nb) {
      advance_a = true;
    } else {
      const double da = angle_a(i + 1);
      const double db = angle_b(j + 1);
      if (std::abs(da - db) > 1e-12) {
        advance_a = da < db;
      } else {
        advance_a = (pos[ai1] - pos[bj]).squaredNorm() <= (pos[ai] - pos[bj1]).squaredNorm();
      }
    }
    if (advance_a) {
      tris.push_back({ai, ai1, bj});
      ++i;
    } else {
      tris.push_back({ai, bj1, bj});
      ++j;
    }
  }
}

}  // namespace

int ring_segments(double radius, double edge) {
  return std::max(3, static_cast<int>(std::lround(2.0 * std::numbers::pi * radius / edge)));
}

TriMesh stitch_rings(const Vec3& first_pole, const std::vector<Ring>& rings, const Vec3& last_pole) {
  assert(!rings.empty());
  TriMesh mesh;
  std::vector<int> start(rings.size());
  mesh.positions.push_back(first_pole);
  for (size_t k = 0; k < rings.size(); ++k) {
    const Ring& r = rings[k];
    start[k] = mesh.num_vertices();
    for (int j = 0; j < r.segments; ++j) {
      const double t = r.phase + 2.0 * std::numbers::pi * j / r.segments;
      mesh.positions.push_back(r.center + r.radius * (std::cos(t) * r.u + std::sin(t) * r.v));
    }
  }
  const int last = mesh.num_vertices();
  mesh.positions.push_back(last_pole);

  const Ring& r0 = rings.front();
  for (int j = 0; j < r0.segments; ++j)
    mesh.triangles.push_back({0, start[0] + (j + 1) % r0.segments, start[0] + j});
  for (size_t k = 0; k + 1 < rings.size(); ++k)
    zip_rings(mesh.triangles, mesh.positions, start[k], rings[k], start[k + 1], rings[k + 1]);
  const Ring& rl = rings.back();
  const int sl = start.back();
  for (int j = 0; j < rl.segments; ++j) mesh.triangles.push_back({sl + j, sl + (j + 1) % rl.segments, last});
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Profile

Profile& Profile::curve(std::function<Vec2(double)> c) {
  end_ = c(1.0);
  pieces_.push_back(std::move(c));
  return *this;
}

Profile& Profile::line_to(const Vec2& p) {
  const Vec2 a = end_;
  return curve([a, p](double t) { return Vec2((1.0 - t) * a + t * p); });
}

Profile& Profile::arc_to(const Vec2& center, double end_angle) {
  const Vec2 d = end_ - center;
  const double radius = d.norm();
  const double a0 = std::atan2(d.y(), d.x());
  return curve([=](double t) {
    const double a = a0 + t * (end_angle - a0);
    return Vec2(center + radius * Vec2(std::cos(a), std::sin(a)));
  });
}

Profile& Profile::bezier_to(const Vec2& control, const Vec2& p) {
  const Vec2 a = end_;
  return curve([=](double t) { return Vec2((1 - t) * (1 - t) * a + 2 * t * (1 - t) * control + t * t * p); });
}

Profile& Profile::spline_through(const std::vector<Vec2>& points) {
  std::vector<Vec2> p;
  p.reserve(points.size() + 3);
  p.push_back(end_);
  p.insert(p.end(), points.begin(), points.end());
  // Phantom ends: mirrored across the axis at a pole (tangent perpendicular to the axis),
  // else reflected through the end point (a natural end).
  const auto phantom = [](const Vec2& end, const Vec2& next) {
    return end.x() == 0.0 ? Vec2(-next.x(), next.y()) : Vec2(2.0 * end - next);
  };
  p.insert(p.begin(), phantom(p[0], p[1]));
  p.push_back(phantom(p.back(), p[p.size() - 2]));
  const int segments = static_cast<int>(p.size()) - 3;
  return curve([p, segments](double t) {
    const double x = std::clamp(t, 0.0, 1.0) * segments;
    const int k = std::min(static_cast<int>(x), segments - 1);
    return catmull_rom(p[k], p[k + 1], p[k + 2], p[k + 3], x - k);
  });
}

std::vector<Vec2> Profile::sample(double edge) const {
  std::vector<Vec2> out{start_};
  for (const auto& piece : pieces_) {
    const double rough = arc_table(piece, 256).length();
    const int dense = std::max(256, static_cast<int>(std::ceil(16.0 * rough / edge)));
    const ArcTable table = arc_table(piece, dense);
    const int n = std::max(1, static_cast<int>(std::lround(table.length() / edge)));
    for (int k = 1; k < n; ++k) out.push_back(piece(table.param_at(table.length() * k / n)));
    out.push_back(piece(1.0));
  }
  return out;
}

TriMesh revolve(const Profile& profile, double edge) {
  const std::vector<Vec2> p = profile.sample(edge);
  assert(p.size() >= 3);
  std::vector<Ring> rings;
  rings.reserve(p.size() - 2);
  for (size_t k = 1; k + 1 < p.size(); ++k) {
    Ring r;
    r.center = Vec3(0.0, p[k].y(), 0.0);
    r.u = Vec3::UnitZ();  // u x v = +y, the axis
    r.v = Vec3::UnitX();
    r.radius = p[k].x();
    r.segments = ring_segments(r.radius, edge);
    r.phase = (k % 2 == 1) ? 0.0 : std::numbers::pi / r.segments;  // staggered rings: near-equilateral triangles
    rings.push_back(r);
  }
  return stitch_rings(Vec3(0.0, p.front().y(), 0.0), rings, Vec3(0.0, p.back().y(), 0.0));
}

// ---------------------------------------------------------------------------------------------
// Swept tube

TriMesh capped_tube(const std::function<Vec3(double)>& curve, double radius, int segments) {
  const double around = 2.0 * std::numbers::pi * radius / segments;
  const double step = around * std::sqrt(3.0) / 2.0;  // staggered rings of equilateral triangles
  const ArcTable table = arc_table(curve, 1 << 15);
  const int m = std::max(1, static_cast<int>(std::lround(table.length() / step)));
  const auto tangent = [&](double t) {
    const double d = 1e-5;
    const double lo = std::max(0.0, t - d);
    const double hi = std::min(1.0, t + d);
    return Vec3((curve(hi) - curve(lo)).normalized());
  };

  // Stations along the curve with rotation-minimizing frames by double reflection
  // (Wang, Juettler, Zheng, Liu 2008, "Computation of rotation minimizing frames").
  std::vector<Vec3> c(m + 1);
  std::vector<Vec3> tan(m + 1);
  std::vector<Vec3> u(m + 1);
  for (int k = 0; k <= m; ++k) {
    const double t = table.param_at(table.length() * k / m);
    c[k] = curve(t);
    tan[k] = tangent(t);
  }
  {
    const Vec3 trial = std::abs(tan[0].x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    u[0] = (trial - trial.dot(tan[0]) * tan[0]).normalized();
  }
  for (int k = 0; k < m; ++k) {
    const Vec3 v1 = c[k + 1] - c[k];
    const double c1 = v1.squaredNorm();
    const Vec3 rl = u[k] - (2.0 / c1) * v1.dot(u[k]) * v1;
    const Vec3 tl = tan[k] - (2.0 / c1) * v1.dot(tan[k]) * v1;
    const Vec3 v2 = tan[k + 1] - tl;
    const double c2 = v2.squaredNorm();
    Vec3 next = c2 > 1e-30 ? Vec3(rl - (2.0 / c2) * v2.dot(rl) * v2) : rl;
    u[k + 1] = (next - next.dot(tan[k + 1]) * tan[k + 1]).normalized();
  }

  std::vector<Ring> rings;
  const auto push = [&](const Vec3& center, const Vec3& t, const Vec3& uu, double rad) {
    Ring r;
    r.center = center;
    r.u = uu;
    r.v = t.cross(uu);  // u x (t x u) = t
    r.radius = rad;
    r.segments = ring_segments(rad, around);
    r.phase = (rings.size() % 2 == 0) ? 0.0 : std::numbers::pi / r.segments;
    rings.push_back(r);
  };
  const int q = std::max(1, static_cast<int>(std::lround(0.5 * std::numbers::pi * radius / step)));
  for (int k = 1; k < q; ++k) {  // start cap, from near the pole to the tube
    const double phi = 0.5 * std::numbers::pi * k / q;
    push(c[0] - radius * std::cos(phi) * tan[0], tan[0], u[0], radius * std::sin(phi));
  }
  for (int k = 0; k <= m; ++k) push(c[k], tan[k], u[k], radius);
  for (int k = q - 1; k >= 1; --k) {
    const double phi = 0.5 * std::numbers::pi * k / q;
    push(c[m] + radius * std::cos(phi) * tan[m], tan[m], u[m], radius * std::sin(phi));
  }
  return stitch_rings(c[0] - radius * tan[0], rings, c[m] + radius * tan[m]);
}

// ---------------------------------------------------------------------------------------------
// Union of boxes

TriMesh box_union(const std::vector<Box>& boxes, double edge) {
  // Grid lines: every box face, each interval cut into cells about `edge` wide.
  std::array<std::vector<double>, 3> nodes;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> breaks;
    for (const Box& b : boxes) {
      breaks.push_back(b.lo[a]);
      breaks.push_back(b.hi[a]);
    }
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    nodes[a].push_back(breaks.front());
    for (size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double len = breaks[k + 1] - breaks[k];
      const int n = std::max(1, static_cast<int>(std::lround(len / edge)));
      for (int i = 1; i < n; ++i) nodes[a].push_back(breaks[k] + len * i / n);
      nodes[a].push_back(breaks[k + 1]);
    }
  }
  const std::array<int, 3> cells = {static_cast<int>(nodes[0].size()) - 1, static_cast<int>(nodes[1].size()) - 1,
                                    static_cast<int>(nodes[2].size()) - 1};
  const auto center = [&](const std::array<int, 3>& c) {
    return Vec3(0.5 * (nodes[0][c[0]] + nodes[0][c[0] + 1]), 0.5 * (nodes[1][c[1]] + nodes[1][c[1] + 1]),
                0.5 * (nodes[2][c[2]] + nodes[2][c[2] + 1]));
  };
  const auto in_box = [](const Box& b, const Vec3& p) {
    return (p.array() > b.lo.array()).all() && (p.array() < b.hi.array()).all();
  };
  const auto inside = [&](const std::array<int, 3>& c) {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= cells[a]) return false;
    const Vec3 p = center(c);
    return std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) { return in_box(b, p); });
  };
  const auto node_index = [&](int a, double x) {
    return static_cast<int>(std::lower_bound(nodes[a].begin(), nodes[a].end(), x) - nodes[a].begin());
  };

  TriMesh mesh;
  std::unordered_map<long long, int> vertex;
  const auto vid = [&](const std::array<int, 3>& n) {
    const long long key =
        (static_cast<long long>(n[0]) * (cells[1] + 1) + n[1]) * static_cast<long long>(cells[2] + 1) + n[2];
    const auto [it, fresh] = vertex.try_emplace(key, mesh.num_vertices());
    if (fresh) mesh.positions.emplace_back(nodes[0][n[0]], nodes[1][n[1]], nodes[2][n[2]]);
    return it->second;
  };

  for (size_t bi = 0; bi < boxes.size(); ++bi) {
    const Box& box = boxes[bi];
    std::array<int, 3> lo{};
    std::array<int, 3> hi{};
    for (int a = 0; a < 3; ++a) {
      lo[a] = node_index(a, box.lo[a]);
      hi[a] = node_index(a, box.hi[a]);
    }
    std::array<int, 3> c{};
    for (c[0] = lo[0]; c[0] < hi[0]; ++c[0])
      for (c[1] = lo[1]; c[1] < hi[1]; ++c[1])
        for (c[2] = lo[2]; c[2] < hi[2]; ++c[2]) {
          bool deep = true;  // all six neighbours in this box: no boundary face
          for (int a = 0; a < 3; ++a) deep = deep && c[a] > lo[a] && c[a] + 1 < hi[a];
          if (deep) continue;
          const Vec3 p = center(c);
          if (std::any_of(boxes.begin(), boxes.begin() + bi, [&](const Box& b) { return in_box(b, p); }))
            continue;  // an earlier box owns this cell
          for (int a = 0; a < 3; ++a)
            for (int side = 0; side < 2; ++side) {
              std::array<int, 3> nb = c;
              nb[a] += side ? 1 : -1;
              if (inside(nb)) continue;
              // The face's corners in the (b, c) axes, e_b x e_c = e_a: counter-clockwise seen
              // from +a; reversed for the -a face.
              const int ab = (a + 1) % 3;
              const int ac = (a + 2) % 3;
              std::array<std::array<int, 2>, 4> uv = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
              if (!side) std::swap(uv[1], uv[3]);
              std::array<int, 4> q{};
              for (int k = 0; k < 4; ++k) {
                std::array<int, 3> n = c;
                n[a] = c[a] + side;
                n[ab] = c[ab] + uv[k][0];
                n[ac] = c[ac] + uv[k][1];
                q[k] = vid(n);
              }
              add_quad_split(mesh.triangles, mesh.positions, q[0], q[1], q[2], q[3]);
            }
        }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Extrusion

TriMesh extrude(const PlanarMesh& region, double depth, int layers) {
  const int np = static_cast<int>(region.points.size());
  layers = std::max(1, layers);
  TriMesh mesh;
  for (int layer : {0, layers})
    for (const Vec2& p : region.points) mesh.positions.emplace_back(p.x(), p.y(), depth * (double(layer) / layers - 0.5));
  for (const Tri& t : region.triangles) {
    mesh.triangles.push_back({np + t[0], np + t[1], np + t[2]});  // top, facing +z
    mesh.triangles.push_back({t[2], t[1], t[0]});                 // bottom, facing -z
  }
  // Boundary: directed edges whose reverse no triangle has; the region lies to their left.
  std::map<std::pair<int, int>, int> directed;
  for (const Tri& t : region.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::map<int, std::vector<int>> column;  // boundary point -> vertex per layer
  const auto at = [&](int p, int layer) {
    auto& col = column[p];
    if (col.empty()) {
      col.resize(layers + 1);
      col[0] = p;
      col[layers] = np + p;
      for (int l = 1; l < layers; ++l) {
        col[l] = mesh.num_vertices();
        const Vec2& q = region.points[p];
        mesh.positions.emplace_back(q.x(), q.y(), depth * (double(l) / layers - 0.5));
      }
    }
    return col[layer];
  };
  for (const auto& [e, count] : directed) {
    if (directed.count({e.second, e.first})) continue;
    const auto [a, b] = e;
    // Outward of the edge a -> b is its right side: quad (a_l, b_l, b_l+1, a_l+1).
    for (int l = 0; l < layers; ++l)
      add_quad_split(mesh.triangles, mesh.positions, at(a, l), at(b, l), at(b, l + 1), at(a, l + 1));
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Subdivided polyhedra

PolyhedronBuilder::PolyhedronBuilder(std::vector<Vec3> corners) { mesh_.positions = std::move(corners); }

int PolyhedronBuilder::new_vertex(const Vec3& p) {
  mesh_.positions.push_back(p);
  return mesh_.num_vertices() - 1;
}

int PolyhedronBuilder::edge_vertex(int a, int b, int i, int n) {
  if (i == 0) return a;
  if (i == n) return b;
  const auto key = a < b ? std::make_tuple(a, b, n, i) : std::make_tuple(b, a, n, n - i);
  const auto it = edge_vertices_.find(key);
  if (it != edge_vertices_.end()) return it->second;
  const Vec3 p = mesh_.positions[a] + (mesh_.positions[b] - mesh_.positions[a]) * (double(i) / n);
  const int v = new_vertex(p);
  edge_vertices_.emplace(key, v);
  return v;
}

void PolyhedronBuilder::add_cell(int a, int b, int c, int d) { add_quad_split(mesh_.triangles, mesh_.positions, a, b, c, d); }

void PolyhedronBuilder::add_triangle(int a, int b, int c, int f) {
  const Vec3 pa = mesh_.positions[a];
  const Vec3 eb = mesh_.positions[b] - pa;
  const Vec3 ec = mesh_.positions[c] - pa;
  std::vector<int> grid((f + 1) * (f + 1), -1);
  const auto node = [&](int i, int j) -> int {
    int& v = grid[i * (f + 1) + j];
    if (v >= 0) return v;
    if (j == 0) v = edge_vertex(a, b, i, f);
    else if (i == 0) v = edge_vertex(a, c, j, f);
    else if (i + j == f) v = edge_vertex(b, c, j, f);
    else v = new_vertex(pa + eb * (double(i) / f) + ec * (double(j) / f));
    return v;
  };
  for (int j = 0; j < f; ++j)
    for (int i = 0; i + j < f; ++i) {
      mesh_.triangles.push_back({node(i, j), node(i + 1, j), node(i, j + 1)});
      if (i + j + 1 < f) mesh_.triangles.push_back({node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)});
    }
}

void PolyhedronBuilder::add_quad(int a, int b, int c, int d, int nu, int nv) {
  const Vec3 pa = mesh_.positions[a];
  const Vec3 pb = mesh_.positions[b];
  const Vec3 pc = mesh_.positions[c];
  const Vec3 pd = mesh_.positions[d];
  std::vector<int> grid((nu + 1) * (nv + 1), -1);
  const auto node = [&](int i, int j) -> int {
    int& v = grid[i * (nv + 1) + j];
    if (v >= 0) return v;
    if (j == 0) v = edge_vertex(a, b, i, nu);
    else if (j == nv) v = edge_vertex(d, c, i, nu);
    else if (i == 0) v = edge_vertex(a, d, j, nv);
    else if (i == nu) v = edge_vertex(b, c, j, nv);
    else {
      const double s = double(i) / nu;
      const double t = double(j) / nv;
      v = new_vertex((1 - s) * (1 - t) * pa + s * (1 - t) * pb + s * t * pc + (1 - s) * t * pd);
    }
    return v;
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) add_cell(node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1));
}

}  // namespace mm
