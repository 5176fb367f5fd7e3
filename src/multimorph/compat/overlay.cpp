#include "multimorph/compat/overlay.h"

#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "multimorph/compat/point_location.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/topology.h"

namespace mm {
namespace {

// ---------------------------------------------------------------------------------------------
// Orientation with symbolic perturbation. B's map is rotated by an infinitesimal angle eps about
// kAxis: R x = x + eps k×x + eps²/2 k×(k×x) + O(eps³). det[Rp, q, r] (B-labelled arguments
// rotated) is a polynomial in eps; its sign is the sign of its first non-zero coefficient. The
// constant term is det[p, q, r]; the others are evaluated exactly in rationals (rare: exact zeros).

const Vec3 kAxis(0.5772156649015329, 0.3183098861837907, 0.7320508075688772);

template <class NT>
using V3 = std::array<NT, 3>;

template <class NT>
V3<NT> cross(const V3<NT>& a, const V3<NT>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class NT>
NT det(const V3<NT>& a, const V3<NT>& b, const V3<NT>& c) {
  const V3<NT> bc = cross(b, c);
  return a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
}

// The coefficients of eps and 2 eps² in det[R p0, R p1, R p2], R applied to the B-labelled points.
template <class NT>
std::array<NT, 2> perturbation_terms(const std::array<Vec3, 3>& p, const std::array<bool, 3>& is_b) {
  const V3<NT> k{NT(kAxis.x()), NT(kAxis.y()), NT(kAxis.z())};
  std::array<V3<NT>, 3> x, kx, kkx;
  for (int i = 0; i < 3; ++i) {
    x[i] = {NT(p[i].x()), NT(p[i].y()), NT(p[i].z())};
    kx[i] = cross(k, x[i]);
    kkx[i] = cross(k, kx[i]);
  }
  auto with = [&](int i, const V3<NT>& vi, int j = -1, const V3<NT>* vj = nullptr) {
    std::array<V3<NT>, 3> m = x;
    m[i] = vi;
    if (j >= 0) m[j] = *vj;
    return det(m[0], m[1], m[2]);
  };
  NT first(0), second(0);
  for (int i = 0; i < 3; ++i) {
    if (!is_b[i]) continue;
    first += with(i, kx[i]);
    second += with(i, kkx[i]);
    for (int j = i + 1; j < 3; ++j)
      if (is_b[j]) second += NT(2) * with(i, kx[i], j, &kx[j]);
  }
  return {first, second};
}

// Sign of det[p0, p1, p2] when it is exactly zero: of the first non-zero perturbation term.
// Interval arithmetic decides almost always; exact rationals otherwise.
int perturbed_sign(const std::array<Vec3, 3>& p, const std::array<bool, 3>& is_b) {
  {
    const CGAL::Protect_FPU_rounding<true> rounding;
    const auto t = perturbation_terms<CGAL::Interval_nt<false>>(p, is_b);
    if (t[0].inf() > 0) return 1;
    if (t[0].sup() < 0) return -1;
    if (t[0].inf() == 0 && t[0].sup() == 0) {  // certainly zero: the next term
      if (t[1].inf() > 0) return 1;
      if (t[1].sup() < 0) return -1;
    }
  }
  const auto t = perturbation_terms<CGAL::Gmpq>(p, is_b);
  for (const auto& c : t)
    if (CGAL::sign(c) != CGAL::ZERO) return CGAL::sign(c) > 0 ? 1 : -1;
  throw SolverError("overlay: a configuration too degenerate for the perturbation (report this input)");
}

// One map of the overlay with its topology; `is_b` says which way the perturbation applies.
struct Host {
  const MappedShapes& map;
  bool is_b;
  MeshTopology topo;
  std::vector<int> forward;  // per edge: the half-edge running v0 -> v1

  Host(const MappedShapes& m, bool b) : map(m), is_b(b), topo(build_topology(TriMesh{m.directions, m.triangles})) {
    forward.resize(topo.edges.size());
    for (size_t e = 0; e < topo.edges.size(); ++e) {
      const int h = topo.edges[e].halfedge;
      forward[e] = map.triangles[h / 3][h % 3] == topo.edges[e].v0 ? h : topo.twin[h];
      if (topo.twin[h] < 0) throw SolverError("overlay: the map has a boundary edge");
    }
  }
  [[nodiscard]] const Vec3& dir(int v) const { return map.directions[v]; }
  [[nodiscard]] int corner(int f, int k) const { return map.triangles[f][k]; }
};

class Predicates {
 public:
  // Sign of det[p, q, r] where p, q are points of map `pq_b` and r of the other map.
  int side(const Vec3& p, const Vec3& q, const Vec3& r, bool pq_b) const {
    const int s = orientation_on_sphere(p, q, r);
    if (s != 0) return s;
    ++degenerate;
    return perturbed_sign({p, q, r}, {pq_b, pq_b, !pq_b});
  }
  mutable std::atomic<int> degenerate{0};
};

// Is guest point x (of the other map) strictly inside host triangle f?
bool inside(const Host& h, const Predicates& pr, int f, const Vec3& x) {
  for (int k = 0; k < 3; ++k)
    if (pr.side(h.dir(h.corner(f, k)), h.dir(h.corner(f, (k + 1) % 3)), x, h.is_b) < 0) return false;
  return true;
}

// The host triangle containing guest point x, by a visibility walk from a nearby start triangle.
int locate_exact(const Host& h, const Predicates& pr, int f, const Vec3& x) {
  const int nf = static_cast<int>(h.map.triangles.size());
  unsigned turn = 0;
  for (int step = 0; step <= nf; ++step) {
    int exit = -1;
    for (int i = 0; i < 3 && exit < 0; ++i) {
      const int k = static_cast<int>((i + turn) % 3);  // rotating start breaks walk cycles
      if (pr.side(h.dir(h.corner(f, k)), h.dir(h.corner(f, (k + 1) % 3)), x, h.is_b) < 0) exit = k;
    }
    if (exit < 0) return f;
    f = h.topo.twin[3 * f + exit] / 3;
    turn = turn * 1103515245u + 12345u;
  }
  throw SolverError("overlay: point location did not converge (the map is not a valid triangulation)");
}

// Walks the guest arc p -> q through the host map from triangle f (which contains p); returns the
// host half-edges it crosses, in order. Each is crossed from its right-hand start to its
// left-hand end as seen along the arc.
std::vector<int> walk(const Host& h, const Predicates& pr, int f, const Vec3& p, const Vec3& q) {
  std::vector<int> crossed;
  if (inside(h, pr, f, q)) return crossed;
  // Guest-vs-host arcs: side of a host vertex w relative to the guest arc p -> q.
  auto left = [&](int w) { return pr.side(p, q, h.dir(w), !h.is_b) > 0; };
  int k = -1;  // the exit edge of the first triangle: start right of the arc, end left
  for (int i = 0; i < 3 && k < 0; ++i)
    if (!left(h.corner(f, i)) && left(h.corner(f, (i + 1) % 3))) k = i;
  if (k < 0) throw SolverError("overlay: an arc does not leave its first triangle (invalid map)");
  const size_t limit = h.map.triangles.size();
  while (crossed.size() <= limit) {
    crossed.push_back(3 * f + k);
    const int t = h.topo.twin[3 * f + k];
    f = t / 3;
    if (inside(h, pr, f, q)) return crossed;
    // Entered through (left end, right end) = corners (t%3, t%3+1); the third corner decides.
    const int kk = t % 3;
    k = left(h.corner(f, (kk + 2) % 3)) ? (kk + 1) % 3 : (kk + 2) % 3;
  }
  throw SolverError("overlay: an arc walk did not end (the map is not a valid triangulation)");
}

// Where the chord p0 -> p1 meets the plane through the centre and the arc q0 -> q1, in [0, 1].
double chord_parameter(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 n = q0.cross(q1);
  const double den = (p0 - p1).dot(n);
  return den != 0 ? std::clamp(p0.dot(n) / den, 0.0, 1.0) : 0.5;
}

// One map's side of the overlay: for each of its edges, the crossings along it in order.
struct EdgeCrossings {
  std::vector<int> offset;  // #E+1 CSR offsets
  std::vector<int> id;      // crossing ids along each edge, from v0 to v1
  [[nodiscard]] int count(int e) const { return offset[e + 1] - offset[e]; }
  [[nodiscard]] int segment(int e, int j) const { return offset[e] + e + j; }  // j in [0, count]
};

struct Crossing {
  int edge_a, edge_b;  // the two edges
  int pos_a, pos_b;    // index along each edge's list
  bool b0_left;        // B edge's v0 lies left of the A edge run v0 -> v1
  bool a0_left;        // A edge's v0 lies left of the B edge run v0 -> v1
};

// Triangulates a convex polygon (vertex directions on the sphere) maximizing the smallest angle.
void triangulate(const std::vector<int>& poly, const std::vector<Vec3>& dir, std::vector<Tri>& out) {
  const int k = static_cast<int>(poly.size());
  if (k == 3) {
    out.push_back({poly[0], poly[1], poly[2]});
    return;
  }
  auto min_angle = [&](int i, int j, int l) {
    const Vec3& a = dir[poly[i]];
    const Vec3& b = dir[poly[j]];
    const Vec3& c = dir[poly[l]];
    auto angle = [](const Vec3& u, const Vec3& v) {
      return std::atan2(u.cross(v).norm(), u.dot(v));
    };
    return std::min({angle(b - a, c - a), angle(c - b, a - b), angle(a - c, b - c)});
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // best[i][j]: best smallest angle over triangulations of the sub-polygon i..j.
  std::vector<double> best(k * k, kInf);
  std::vector<int> split(k * k, -1);
  for (int len = 2; len < k; ++len)
    for (int i = 0; i + len < k; ++i) {
      const int j = i + len;
      double b = -1;
      for (int m = i + 1; m < j; ++m) {
        const double q = std::min({min_angle(i, m, j), m - i > 1 ? best[i * k + m] : kInf,
                                   j - m > 1 ? best[m * k + j] : kInf});
        if (q > b) b = q, split[i * k + j] = m;
      }
      best[i * k + j] = b;
    }
  auto emit = [&](auto&& self, int i, int j) -> void {
    if (j - i < 2) return;
    const int m = split[i * k + j];
    out.push_back({poly[i], poly[m], poly[j]});
    self(self, i, m);
    self(self, m, j);
  };
  emit(emit, 0, k - 1);
}

// Host half-edges crossed by every guest edge, per guest edge (parallel).
std::vector<std::vector<int>> walk_all(const Host& host, const Host& guest, const Predicates& pr,
                                       const std::vector<int>& guest_vertex_face) {
  std::vector<std::vector<int>> out(guest.topo.edges.size());
  tbb::parallel_for(size_t{0}, out.size(), [&](size_t e) {
    const Edge& ed = guest.topo.edges[e];
    out[e] = walk(host, pr, guest_vertex_face[ed.v0], guest.dir(ed.v0), guest.dir(ed.v1));
  });
  return out;
}

// For every guest vertex, the host triangle that contains it (perturbed, exact).
std::vector<int> locate_all(const Host& host, const MappedShapes& guest, const Predicates& pr) {
  const SphereLocator locator(host.map.triangles, host.map.directions);
  const auto near = locator.locate(guest.directions);
  std::vector<int> face(near.size());
  tbb::parallel_for(size_t{0}, near.size(), [&](size_t v) {
    face[v] = locate_exact(host, pr, near[v].face, guest.directions[v]);
  });
  return face;
}

}  // namespace

MappedShapes overlay(const MappedShapes& a, const MappedShapes& b, OverlayStats* stats) {
  const Host A(a, false), B(b, true);
  const Predicates pr;
  const int na = static_cast<int>(a.directions.size()), nb = static_cast<int>(b.directions.size());

  // 1. Locate each map's vertices in the other; walk each map's edges through the other.
  const std::vector<int> a_in_b = locate_all(B, a, pr), b_in_a = locate_all(A, b, pr);
  const auto a_walks = walk_all(B, A, pr, a_in_b);  // B half-edges crossed by each A edge
  const auto b_walks = walk_all(A, B, pr, b_in_a);  // A half-edges crossed by each B edge

  // 2. Crossings, numbered in A-edge order; B's lists matched to them by their edge pair.
  std::vector<Crossing> crossings;
  EdgeCrossings xa, xb;
  xa.offset.assign(A.topo.edges.size() + 1, 0);
  for (size_t e = 0; e < a_walks.size(); ++e) {
    xa.offset[e + 1] = xa.offset[e] + static_cast<int>(a_walks[e].size());
    for (size_t j = 0; j < a_walks[e].size(); ++j) {
      const int h = a_walks[e][j];  // crossed from its start (right of the A arc) to its end (left)
      const int eb = B.topo.halfedge_edge[h];
      const int left_end = B.corner(h / 3, (h % 3 + 1) % 3);
      crossings.push_back({static_cast<int>(e), eb, static_cast<int>(j), -1, B.topo.edges[eb].v0 == left_end, false});
    }
  }
  xa.id.resize(crossings.size());
  std::iota(xa.id.begin(), xa.id.end(), 0);
  std::vector<std::array<int, 3>> from_b;  // (edge a, edge b, index along b)
  xb.offset.assign(B.topo.edges.size() + 1, 0);
  for (size_t e = 0; e < b_walks.size(); ++e) {
    xb.offset[e + 1] = xb.offset[e] + static_cast<int>(b_walks[e].size());
    for (size_t j = 0; j < b_walks[e].size(); ++j)
      from_b.push_back({A.topo.halfedge_edge[b_walks[e][j]], static_cast<int>(e), static_cast<int>(j)});
  }
  if (from_b.size() != crossings.size())
    throw SolverError("overlay: the two maps' edge walks disagree (" + std::to_string(crossings.size()) + " vs " +
                      std::to_string(from_b.size()) + " crossings)");
  std::vector<int> order(crossings.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int c) { return std::pair(crossings[c].edge_a, crossings[c].edge_b); };
  std::sort(order.begin(), order.end(), [&](int x, int y) { return key(x) < key(y); });
  std::sort(from_b.begin(), from_b.end());
  xb.id.resize(crossings.size());
  for (size_t i = 0; i < order.size(); ++i) {
    Crossing& c = crossings[order[i]];
    if (from_b[i][0] != c.edge_a || from_b[i][1] != c.edge_b)
      throw SolverError("overlay: the two maps' edge walks disagree on a crossing");
    c.pos_b = from_b[i][2];
    xb.id[xb.offset[c.edge_b] + c.pos_b] = order[i];
    const int h = b_walks[c.edge_b][c.pos_b];  // A half-edge crossed right -> left of the B arc
    c.a0_left = A.topo.edges[c.edge_a].v0 == A.corner(h / 3, (h % 3 + 1) % 3);
  }

  // 3. Vertices: A's, B's, crossings; directions and every shape's position.
  const int nc = static_cast<int>(crossings.size());
  const int nv = na + nb + nc;
  MappedShapes out;
  out.directions.resize(nv);
  const size_t sa = a.shapes.size(), sb = b.shapes.size();
  out.shapes.assign(sa + sb, std::vector<Vec3>(nv));
  auto sample = [](const MappedShapes& m, int f, const Vec3& d, std::vector<std::vector<Vec3>>& dst, size_t first, int v) {
    const Tri& t = m.triangles[f];
    const Vec3 w = chord_barycentric(m.directions[t[0]], m.directions[t[1]], m.directions[t[2]], d);
    for (size_t s = 0; s < m.shapes.size(); ++s)
      dst[first + s][v] = w[0] * m.shapes[s][t[0]] + w[1] * m.shapes[s][t[1]] + w[2] * m.shapes[s][t[2]];
  };
  tbb::parallel_for(0, na, [&](int v) {
    out.directions[v] = a.directions[v];
    for (size_t s = 0; s < sa; ++s) out.shapes[s][v] = a.shapes[s][v];
    sample(b, a_in_b[v], a.directions[v], out.shapes, sa, v);
  });
  tbb::parallel_for(0, nb, [&](int v) {
    out.directions[na + v] = b.directions[v];
    for (size_t s = 0; s < sb; ++s) out.shapes[sa + s][na + v] = b.shapes[s][v];
    sample(a, b_in_a[v], b.directions[v], out.shapes, 0, na + v);
  });
  tbb::parallel_for(0, nc, [&](int c) {
    const Crossing& x = crossings[c];
    const Edge& ea = A.topo.edges[x.edge_a];
    const Edge& eb = B.topo.edges[x.edge_b];
    const double ta = chord_parameter(a.directions[ea.v0], a.directions[ea.v1], b.directions[eb.v0], b.directions[eb.v1]);
    const double tb = chord_parameter(b.directions[eb.v0], b.directions[eb.v1], a.directions[ea.v0], a.directions[ea.v1]);
    const int v = na + nb + c;
    out.directions[v] = (a.directions[ea.v0] + ta * (a.directions[ea.v1] - a.directions[ea.v0])).normalized();
    for (size_t s = 0; s < sa; ++s)
      out.shapes[s][v] = a.shapes[s][ea.v0] + ta * (a.shapes[s][ea.v1] - a.shapes[s][ea.v0]);
    for (size_t s = 0; s < sb; ++s)
      out.shapes[sa + s][v] = b.shapes[s][eb.v0] + tb * (b.shapes[s][eb.v1] - b.shapes[s][eb.v0]);
  });

  // 4. Cells: walk the faces of the overlay graph (face on the left of each half-edge).
  // Segment j of edge e runs between consecutive points of {v0, crossings..., v1}; half-edge
  // 2*segment + dir, dir 0 = v0 -> v1. A's segments first, then B's.
  const int seg_a = static_cast<int>(crossings.size() + A.topo.edges.size());
  const int seg_total = seg_a + static_cast<int>(crossings.size() + B.topo.edges.size());
  std::vector<int> seg_edge(seg_total);  // edge of each segment (B's offset by #E_A)
  for (int e = 0; e < static_cast<int>(A.topo.edges.size()); ++e)
    for (int j = 0; j <= xa.count(e); ++j) seg_edge[xa.segment(e, j)] = e;
  for (int e = 0; e < static_cast<int>(B.topo.edges.size()); ++e)
    for (int j = 0; j <= xb.count(e); ++j) seg_edge[seg_a + xb.segment(e, j)] = e;

  struct Step {
    bool on_b;
    int edge, j, dir;
  };
  auto decode = [&](int he) {
    const int s = he / 2;
    const bool on_b = s >= seg_a;
    const int e = seg_edge[s];
    const EdgeCrossings& x = on_b ? xb : xa;
    return Step{on_b, e, (on_b ? s - seg_a : s) - x.offset[e] - e, he % 2};
  };
  auto encode = [&](bool on_b, int e, int j, int dir) {
    return 2 * ((on_b ? seg_a + xb.segment(e, j) : xa.segment(e, j))) + dir;
  };
  // Overlay vertex at point i of edge e's list {v0, crossings..., v1}.
  auto point = [&](bool on_b, int e, int i) {
    const Host& h = on_b ? B : A;
    const EdgeCrossings& x = on_b ? xb : xa;
    const int m = x.count(e);
    if (i == 0) return (on_b ? na : 0) + h.topo.edges[e].v0;
    if (i == m + 1) return (on_b ? na : 0) + h.topo.edges[e].v1;
    return na + nb + x.id[x.offset[e] + i - 1];
  };
  auto origin = [&](const Step& s) { return point(s.on_b, s.edge, s.dir == 0 ? s.j : s.j + 1); };
  auto next = [&](const Step& s) {
    const EdgeCrossings& x = s.on_b ? xb : xa;
    const int m = x.count(s.edge);
    const int end = s.dir == 0 ? s.j + 1 : s.j;  // index of the point we arrive at
    if (end == 0 || end == m + 1) {  // a vertex of this edge's own map: next edge of the face on the left
      const Host& h = s.on_b ? B : A;
      const int fwd = h.forward[s.edge];
      const int he = s.dir == 0 ? fwd : h.topo.twin[fwd];
      const int n = 3 * (he / 3) + (he % 3 + 1) % 3;
      const int e2 = h.topo.halfedge_edge[n];
      const int dir2 = n == h.forward[e2] ? 0 : 1;
      const EdgeCrossings& x2 = s.on_b ? xb : xa;
      return encode(s.on_b, e2, dir2 == 0 ? 0 : x2.count(e2), dir2);
    }
    // A crossing: turn left onto the other map's edge.
    const Crossing& c = crossings[x.id[x.offset[s.edge] + end - 1]];
    const bool v0_left = (s.on_b ? c.a0_left : c.b0_left) == (s.dir == 0);
    const int other = s.on_b ? c.edge_a : c.edge_b;
    const int pos = s.on_b ? c.pos_a : c.pos_b;
    return v0_left ? encode(!s.on_b, other, pos, 1) : encode(!s.on_b, other, pos + 1, 0);
  };
  std::vector<char> seen(2 * static_cast<size_t>(seg_total), 0);
  std::vector<int> poly;
  for (int start = 0; start < 2 * seg_total; ++start) {
    if (seen[start]) continue;
    poly.clear();
    int he = start;
    while (!seen[he]) {
      seen[he] = 1;
      const Step s = decode(he);
      poly.push_back(origin(s));
      he = next(s);
      if (poly.size() > 64) throw SolverError("overlay: a cell does not close (invalid map)");
    }
    if (he != start || poly.size() < 3) throw SolverError("overlay: a cell does not close (invalid map)");
    triangulate(poly, out.directions, out.triangles);
  }
  if (stats) *stats = {nc, pr.degenerate.load()};
  return out;
}

}  // namespace mm
