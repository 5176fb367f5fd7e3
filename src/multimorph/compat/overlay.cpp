#include "multimorph/compat/overlay.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <span>
#include <string>

#include "multimorph/compat/detail/convex_cell.h"
#include "multimorph/compat/detail/perturbed_predicates.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/core/topology.h"

namespace mm {
namespace {

using detail::Arc;
using detail::arc_normals_sign;
using detail::kPerturbationAxis;
using detail::perturbed_sign;

// ---------------------------------------------------------------------------------------------
// One map with its topology.
struct Host {
  const MappedShapes& map;
  MeshTopology topo;
  std::vector<int> forward;  // per edge: the half-edge running v0 -> v1

  explicit Host(const MappedShapes& m) : map(m), topo(build_topology(TriMesh{m.directions, m.triangles})) {
    forward.resize(topo.edges.size());
    for (size_t e = 0; e < topo.edges.size(); ++e) {
      const int h = topo.edges[e].halfedge;
      if (topo.twin[h] < 0) throw SolverError("overlay: the map has a boundary edge");
      forward[e] = map.triangles[h / 3][h % 3] == topo.edges[e].v0 ? h : topo.twin[h];
    }
  }
  [[nodiscard]] const Vec3& dir(int v) const { return map.directions[v]; }
  [[nodiscard]] int corner(int f, int k) const { return map.triangles[f][k]; }
  [[nodiscard]] Arc arc(int e) const { return {dir(topo.edges[e].v0), dir(topo.edges[e].v1)}; }
};

class Predicates {
 public:
  // Sign of det[p, q, r] where p, q are points of one map (the later one of the pair when pq_b)
  // and r of the other.
  int side(const Vec3& p, const Vec3& q, const Vec3& r, bool pq_b) const {
    const int s = orientation_on_sphere(p, q, r);
    if (s != 0) return s;
    ++degenerate;
    return perturbed_sign({p, q, r}, {pq_b, pq_b, !pq_b});
  }
  mutable std::atomic<int> degenerate{0};
};

// In the functions below the host map is the later map of its pair when `host_b`.

// Is guest point x (of the other map) strictly inside host triangle f?
bool inside(const Host& h, bool host_b, const Predicates& pr, int f, const Vec3& x) {
  for (int k = 0; k < 3; ++k)
    if (pr.side(h.dir(h.corner(f, k)), h.dir(h.corner(f, (k + 1) % 3)), x, host_b) < 0) return false;
  return true;
}

// The host triangle containing guest point x, by a visibility walk from a nearby start triangle.
int locate_exact(const Host& h, bool host_b, const Predicates& pr, int f, const Vec3& x) {
  const int nf = static_cast<int>(h.map.triangles.size());
  unsigned turn = 0;
  for (int step = 0; step <= nf; ++step) {
    int exit = -1;
    for (int i = 0; i < 3 && exit < 0; ++i) {
      const int k = static_cast<int>((i + turn) % 3);  // rotating start breaks walk cycles
      if (pr.side(h.dir(h.corner(f, k)), h.dir(h.corner(f, (k + 1) % 3)), x, host_b) < 0) exit = k;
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
std::vector<int> walk(const Host& h, bool host_b, const Predicates& pr, int f, const Vec3& p, const Vec3& q) {
  std::vector<int> crossed;
  if (inside(h, host_b, pr, f, q)) return crossed;
  // Guest-vs-host arcs: side of a host vertex w relative to the guest arc p -> q.
  auto left = [&](int w) { return pr.side(p, q, h.dir(w), !host_b) > 0; };
  int k = -1;  // the exit edge of the first triangle: start right of the arc, end left
  for (int i = 0; i < 3 && k < 0; ++i)
    if (!left(h.corner(f, i)) && left(h.corner(f, (i + 1) % 3))) k = i;
  if (k < 0) throw SolverError("overlay: an arc does not leave its first triangle (invalid map)");
  const size_t limit = h.map.triangles.size();
  while (crossed.size() <= limit) {
    crossed.push_back(3 * f + k);
    const int t = h.topo.twin[3 * f + k];
    f = t / 3;
    if (inside(h, host_b, pr, f, q)) return crossed;
    // Entered through (left end, right end) = corners (t%3, t%3+1); the third corner decides.
    const int kk = t % 3;
    k = left(h.corner(f, (kk + 2) % 3)) ? (kk + 1) % 3 : (kk + 2) % 3;
  }
  throw SolverError("overlay: an arc walk did not end (the map is not a valid triangulation)");
}

// Where arc a crosses arc b, as the parameter in [0, 1] of the point on a's chord: where the chord
// meets b's plane. Arcs on one great circle cross (by the perturbation) where the circle meets
// its rotated copy, at ±(k − (k·n)n), the rotation axis projected onto the plane: the sign on a.
double crossing_parameter(const Arc& a, const Arc& b) {
  Vec3 n = b[0].cross(b[1]);
  if (orientation_on_sphere(b[0], b[1], a[0]) == 0 && orientation_on_sphere(b[0], b[1], a[1]) == 0) {
    const Vec3 na = a[0].cross(a[1]);
    Vec3 x = kPerturbationAxis - kPerturbationAxis.dot(na) / na.squaredNorm() * na;
    if (x.dot(a[0] + a[1]) < 0) x = -x;
    n = x.cross(na);  // the plane through x normal to a's: it meets a's chord at x's ray
  }
  const double den = (a[0] - a[1]).dot(n);
  return den != 0 ? std::clamp(a[0].dot(n) / den, 0.0, 1.0) : 0.5;
}

// For each edge of a map, a list along it from v0 to v1 (CSR).
template <class T>
struct EdgeLists {
  std::vector<int> offset;  // #E+1
  std::vector<T> id;
  [[nodiscard]] int count(int e) const { return offset[e + 1] - offset[e]; }
  [[nodiscard]] std::span<const T> of(int e) const { return {id.data() + offset[e], static_cast<size_t>(count(e))}; }
};

// The crossings of two maps A and B (A the earlier one): numbered in A-edge order.
struct PairCrossings {
  struct Crossing {
    int edge_a, edge_b;
    int pos_a, pos_b;  // index along each edge's list of this pair
    bool a0_left;      // A edge's v0 lies left of the B edge run v0 -> v1
    bool b0_left;      // B edge's v0 lies left of the A edge run v0 -> v1
  };
  std::vector<Crossing> crossings;
  EdgeLists<int> xa, xb;  // crossing ids along each A edge, each B edge
  int degenerate = 0;
};

// Host half-edges crossed by every guest edge, per guest edge (parallel).
std::vector<std::vector<int>> walk_all(const Host& host, bool host_b, const Host& guest, const Predicates& pr,
                                       const std::vector<int>& guest_vertex_face) {
  std::vector<std::vector<int>> out(guest.topo.edges.size());
  tbb::parallel_for(size_t{0}, out.size(), [&](size_t e) {
    const Edge& ed = guest.topo.edges[e];
    out[e] = walk(host, host_b, pr, guest_vertex_face[ed.v0], guest.dir(ed.v0), guest.dir(ed.v1));
  });
  return out;
}

// For every guest vertex, the host triangle that contains it (perturbed, exact).
std::vector<int> locate_all(const Host& host, bool host_b, const MappedShapes& guest, const Predicates& pr) {
  const SphereLocator locator(host.map.triangles, host.map.directions);
  const auto near = locator.locate(guest.directions);
  std::vector<int> face(near.size());
  tbb::parallel_for(size_t{0}, near.size(),
                    [&](size_t v) { face[v] = locate_exact(host, host_b, pr, near[v].face, guest.directions[v]); });
  return face;
}

// Every crossing of an A edge with a B edge: each map's edges walked through the other; the two
// walks must find the same crossings, matched by their edge pair.
PairCrossings cross_pair(const Host& A, const Host& B) {
  const Predicates pr;
  const auto a_walks = walk_all(B, true, A, pr, locate_all(B, true, A.map, pr));  // B half-edges crossed by each A edge
  const auto b_walks =
      walk_all(A, false, B, pr, locate_all(A, false, B.map, pr));  // A half-edges crossed by each B edge

  PairCrossings out;
  auto& crossings = out.crossings;
  auto& xa = out.xa;
  auto& xb = out.xb;
  xa.offset.assign(A.topo.edges.size() + 1, 0);
  for (size_t e = 0; e < a_walks.size(); ++e) {
    xa.offset[e + 1] = xa.offset[e] + static_cast<int>(a_walks[e].size());
    for (size_t j = 0; j < a_walks[e].size(); ++j) {
      const int h = a_walks[e][j];  // crossed from its start (right of the A arc) to its end (left)
      const int eb = B.topo.halfedge_edge[h];
      const int left_end = B.corner(h / 3, (h % 3 + 1) % 3);
      crossings.push_back({static_cast<int>(e), eb, static_cast<int>(j), -1, false, B.topo.edges[eb].v0 == left_end});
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
    auto& c = crossings[order[i]];
    if (from_b[i][0] != c.edge_a || from_b[i][1] != c.edge_b)
      throw SolverError("overlay: the two maps' edge walks disagree on a crossing");
    c.pos_b = from_b[i][2];
    xb.id[xb.offset[c.edge_b] + c.pos_b] = order[i];
    const int h = b_walks[c.edge_b][c.pos_b];  // A half-edge crossed right -> left of the B arc
    c.a0_left = A.topo.edges[c.edge_a].v0 == A.corner(h / 3, (h % 3 + 1) % 3);
  }
  out.degenerate = pr.degenerate.load();
  return out;
}

// ---------------------------------------------------------------------------------------------
// The arrangement of all maps: their pairs' crossings and, per map, each edge's crossings in order.
class Arrangement {
 public:
  explicit Arrangement(std::span<const MappedShapes> maps) : n_(static_cast<int>(maps.size())), hosts_(maps.size()) {
    tbb::parallel_for(0, n_, [&](int m) { hosts_[m] = std::make_unique<Host>(maps[m]); });
    pairs_.resize(n_ * (n_ - 1) / 2);
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j) pair_maps_.emplace_back(i, j);  // in index(i, j) order
    lists_.resize(n_);
    for (int m = 0; m < n_; ++m) lists_[m].offset.assign(hosts_[m]->topo.edges.size() + 1, 0);
  }

  //! Computes the crossings of the pairs (i, j), i < j, in parallel; returns how many.
  int cross(const std::vector<std::pair<int, int>>& pairs) {
    tbb::parallel_for(size_t{0}, pairs.size(), [&](size_t k) {
      const auto [i, j] = pairs[k];
      try {
        pairs_[index(i, j)] = std::make_unique<PairCrossings>(cross_pair(*hosts_[i], *hosts_[j]));
      } catch (const SolverError& e) {
        throw OverlayPairError(i, j, e.what());
      }
    });
    int count = 0;
    for (const auto& [i, j] : pairs) count += static_cast<int>(pairs_[index(i, j)]->crossings.size());
    return count;
  }

  //! Adds the crossings of the (computed) `pairs` to each map's edge lists. merge: each list is
  //! merged with each pair's (in order already); otherwise all are sorted at once.
  void add_to_lists(const std::vector<std::pair<int, int>>& pairs, bool merge) {
    tbb::parallel_for(0, n_, [&](int m) {
      std::vector<int> mine;  // pair indices with map m
      for (const auto& [i, j] : pairs)
        if (i == m || j == m) mine.push_back(index(i, j));
      if (mine.empty()) return;
      const EdgeLists<Key>& old = lists_[m];
      const int ne = static_cast<int>(hosts_[m]->topo.edges.size());
      EdgeLists<Key> next;
      next.offset.assign(ne + 1, 0);
      for (int e = 0; e < ne; ++e) {
        int c = old.count(e);
        for (int p : mine) c += side_lists(p, m).count(e);
        next.offset[e + 1] = next.offset[e] + c;
      }
      next.id.resize(next.offset[ne]);
      tbb::parallel_for(0, ne, [&](int e) {
        Key* first = next.id.data() + next.offset[e];
        Key* last = std::copy(old.of(e).begin(), old.of(e).end(), first);
        auto before = [&](Key x, Key y) { return comes_before(m, e, x, y); };
        for (int p : mine) {
          Key* middle = last;
          for (int c : side_lists(p, m).of(e)) *last++ = key(p, c);
          if (merge) std::inplace_merge(first, middle, last, before);
        }
        if (!merge) std::sort(first, last, before);
      });
      lists_[m] = std::move(next);
    });
  }

  //! The supermesh: vertices, cells triangulated, every map's shapes sampled.
  MappedShapes build() const;

  [[nodiscard]] int map_vertices(int m) const { return static_cast<int>(hosts_[m]->map.directions.size()); }
  [[nodiscard]] int pair_crossings(int i, int j) const {
    return static_cast<int>(pairs_[index(i, j)]->crossings.size());
  }
  [[nodiscard]] int degenerate_tests() const {
    int d = degenerate_.load();
    for (const auto& p : pairs_)
      if (p) d += p->degenerate;
    return d;
  }

 private:
  using Key = std::int64_t;  // a crossing: (pair index << 32) | its number in the pair
  static Key key(int pair, int c) { return (static_cast<Key>(pair) << 32) | static_cast<Key>(c); }
  [[nodiscard]] int index(int i, int j) const { return i * n_ - i * (i + 1) / 2 + (j - i - 1); }
  [[nodiscard]] std::pair<int, int> maps_of(int p) const { return pair_maps_[p]; }
  // The lists of pair p along map m's edges (m is one of its two maps).
  [[nodiscard]] const EdgeLists<int>& side_lists(int p, int m) const {
    return maps_of(p).first == m ? pairs_[p]->xa : pairs_[p]->xb;
  }
  // A crossing as seen from map m's edge: the other map and edge, whether m's edge's v0 is left
  // of the other edge, its position along m's edge among its pair's crossings.
  struct Seen {
    int pair, other_map, other_edge;
    bool v0_left;
    int pos;
  };
  [[nodiscard]] Seen seen_from(int m, Key k) const {
    const int p = static_cast<int>(k >> 32);
    const auto& c = pairs_[p]->crossings[static_cast<int>(k & 0xffffffff)];
    const auto [i, j] = maps_of(p);
    return m == i ? Seen{p, j, c.edge_b, c.a0_left, c.pos_a} : Seen{p, i, c.edge_a, c.b0_left, c.pos_b};
  }
  // Does crossing x come before crossing y along map m's edge e (from v0)?
  bool comes_before(int m, int e, Key x, Key y) const {
    const Seen a = seen_from(m, x), b = seen_from(m, y);
    if (a.pair == b.pair) return a.pos < b.pos;  // the walk's order
    const int s =
        arc_normals_sign(hosts_[m]->arc(e), hosts_[a.other_map]->arc(a.other_edge),
                         hosts_[b.other_map]->arc(b.other_edge), a.other_map - m, b.other_map - m, degenerate_);
    return (a.v0_left == b.v0_left) == (s > 0);
  }

  int n_;
  std::vector<std::unique_ptr<Host>> hosts_;
  std::vector<std::unique_ptr<PairCrossings>> pairs_;  // by index(i, j)
  std::vector<std::pair<int, int>> pair_maps_;         // (i, j) of each pair index
  std::vector<EdgeLists<Key>> lists_;                  // per map
  mutable std::atomic<int> degenerate_{0};
};

MappedShapes Arrangement::build() const {
  // Vertices: every map's, then the crossings in pair order.
  std::vector<int> vbase(n_ + 1, 0), shape_base(n_ + 1, 0);
  for (int m = 0; m < n_; ++m) {
    vbase[m + 1] = vbase[m] + map_vertices(m);
    shape_base[m + 1] = shape_base[m] + static_cast<int>(hosts_[m]->map.shapes.size());
  }
  std::vector<int> xbase(pairs_.size() + 1, 0);
  for (size_t p = 0; p < pairs_.size(); ++p) xbase[p + 1] = xbase[p] + static_cast<int>(pairs_[p]->crossings.size());
  const int nvm = vbase[n_], nc = xbase.back(), nv = nvm + nc;

  struct Crossing {
    int map[2], edge[2], pos[2];  // its two maps (earlier first), edges, positions along them
    bool v0_left[2];              // edge k's v0 lies left of the other edge
  };
  std::vector<Crossing> xs(nc);
  for (size_t p = 0; p < pairs_.size(); ++p) {
    const auto [i, j] = maps_of(static_cast<int>(p));
    for (size_t c = 0; c < pairs_[p]->crossings.size(); ++c) {
      const auto& x = pairs_[p]->crossings[c];
      xs[xbase[p] + c] = {{i, j}, {x.edge_a, x.edge_b}, {-1, -1}, {x.a0_left, x.b0_left}};
    }
  }
  // Each map's lists in vertex ids; each crossing's position along its two edges.
  std::vector<EdgeLists<int>> lists(n_);
  for (int m = 0; m < n_; ++m) {
    lists[m].offset = lists_[m].offset;
    lists[m].id.resize(lists_[m].id.size());
    const int ne = static_cast<int>(hosts_[m]->topo.edges.size());
    tbb::parallel_for(0, ne, [&](int e) {
      for (int t = 0; t < lists_[m].count(e); ++t) {
        const Key k = lists_[m].id[lists_[m].offset[e] + t];
        const int c = xbase[k >> 32] + static_cast<int>(k & 0xffffffff);
        lists[m].id[lists[m].offset[e] + t] = c;
        xs[c].pos[xs[c].map[0] == m ? 0 : 1] = t;
      }
    });
  }

  MappedShapes out;
  out.directions.resize(nv);
  for (int m = 0; m < n_; ++m)
    std::copy(hosts_[m]->map.directions.begin(), hosts_[m]->map.directions.end(), out.directions.begin() + vbase[m]);
  tbb::parallel_for(0, nc, [&](int c) {
    const Arc a = hosts_[xs[c].map[0]]->arc(xs[c].edge[0]), b = hosts_[xs[c].map[1]]->arc(xs[c].edge[1]);
    out.directions[nvm + c] = (a[0] + crossing_parameter(a, b) * (a[1] - a[0])).normalized();
  });

  // Cells: walk the faces of the arrangement graph (face on the left of each half-edge). Segment j
  // of map m's edge e runs between points j and j+1 of {v0, crossings..., v1}; half-edge
  // 2*segment + dir, dir 0 = v0 -> v1.
  std::vector<int> seg_base(n_ + 1, 0);
  for (int m = 0; m < n_; ++m)
    seg_base[m + 1] = seg_base[m] + static_cast<int>(lists[m].id.size() + hosts_[m]->topo.edges.size());
  const int seg_total = seg_base[n_];
  std::vector<int> seg_edge(seg_total);
  std::vector<std::uint16_t> seg_map(seg_total);
  auto segment = [&](int m, int e, int j) { return seg_base[m] + lists[m].offset[e] + e + j; };
  for (int m = 0; m < n_; ++m)
    for (int e = 0; e < static_cast<int>(hosts_[m]->topo.edges.size()); ++e)
      for (int j = 0; j <= lists[m].count(e); ++j) seg_edge[segment(m, e, j)] = e, seg_map[segment(m, e, j)] = m;

  struct Step {
    int map, edge, j, dir;
  };
  auto decode = [&](int he) {
    const int s = he / 2, m = seg_map[s], e = seg_edge[s];
    return Step{m, e, s - seg_base[m] - lists[m].offset[e] - e, he % 2};
  };
  auto encode = [&](int m, int e, int j, int dir) { return 2 * segment(m, e, j) + dir; };
  // Arrangement vertex at point i of map m's edge e.
  auto point = [&](int m, int e, int i) {
    const Edge& ed = hosts_[m]->topo.edges[e];
    if (i == 0) return vbase[m] + ed.v0;
    if (i == lists[m].count(e) + 1) return vbase[m] + ed.v1;
    return nvm + lists[m].id[lists[m].offset[e] + i - 1];
  };
  auto origin = [&](const Step& s) { return point(s.map, s.edge, s.dir == 0 ? s.j : s.j + 1); };
  auto next = [&](const Step& s) {
    const int count = lists[s.map].count(s.edge);
    const int end = s.dir == 0 ? s.j + 1 : s.j;  // index of the point we arrive at
    if (end == 0 || end == count + 1) {          // a vertex of this edge's own map: next edge of the face on the left
      const Host& h = *hosts_[s.map];
      const int fwd = h.forward[s.edge];
      const int he = s.dir == 0 ? fwd : h.topo.twin[fwd];
      const int n = 3 * (he / 3) + (he % 3 + 1) % 3;
      const int e2 = h.topo.halfedge_edge[n];
      const int dir2 = n == h.forward[e2] ? 0 : 1;
      return encode(s.map, e2, dir2 == 0 ? 0 : lists[s.map].count(e2), dir2);
    }
    // A crossing: turn left onto the other edge.
    const Crossing& c = xs[lists[s.map].id[lists[s.map].offset[s.edge] + end - 1]];
    const int here = c.map[0] == s.map ? 0 : 1, there = 1 - here;
    const bool other_v0_left = c.v0_left[there] == (s.dir == 0);  // the other edge's v0 is on our left
    const int pos = c.pos[there];
    return other_v0_left ? encode(c.map[there], c.edge[there], pos, 1)
                         : encode(c.map[there], c.edge[there], pos + 1, 0);
  };
  // A cell lies in one triangle of every map, so it has at most 3 sides per map.
  const size_t max_sides = 3 * static_cast<size_t>(n_);
  std::vector<int> cell_of(2 * static_cast<size_t>(seg_total), -1), vertex_cell(nv, -1);
  std::vector<int> poly;
  int cells = 0;
  for (int start = 0; start < 2 * seg_total; ++start) {
    if (cell_of[start] >= 0) continue;
    poly.clear();
    int he = start;
    while (cell_of[he] < 0) {
      cell_of[he] = cells;
      const Step s = decode(he);
      poly.push_back(origin(s));
      vertex_cell[poly.back()] = cells;
      he = next(s);
      if (poly.size() > max_sides) throw SolverError("overlay: a cell does not close (invalid map)");
    }
    if (he != start || poly.size() < 3) throw SolverError("overlay: a cell does not close (invalid map)");
    detail::triangulate_convex_cell(poly, out.directions, out.triangles);
    ++cells;
  }

  // The triangle of map k that holds each cell: cells joined across other maps' edges share it.
  std::vector<std::vector<int>> cell_triangle(n_);
  tbb::parallel_for(0, n_, [&](int k) {
    DisjointSets comp(cells);  // cells joined across the other maps' edges
    for (int s = 0; s < seg_total; ++s)
      if (seg_map[s] != k) comp.unite(cell_of[2 * s], cell_of[2 * s + 1]);
    std::vector<int> at_root(cells, -1);
    const Host& h = *hosts_[k];
    for (int s = seg_base[k]; s < seg_base[k + 1]; ++s) {
      const int fwd = h.forward[seg_edge[s]];  // its triangle is on the left of v0 -> v1
      at_root[comp.find(cell_of[2 * s])] = fwd / 3;
      at_root[comp.find(cell_of[2 * s + 1])] = h.topo.twin[fwd] / 3;
    }
    cell_triangle[k].resize(cells);
    for (int c = 0; c < cells; ++c) cell_triangle[k][c] = at_root[comp.find(c)];
  });

  // Every shape at every vertex: its own position, along its own edge, or barycentric in its
  // triangle of the vertex's cell.
  out.shapes.assign(shape_base[n_], std::vector<Vec3>(nv));
  tbb::parallel_for(0, nv, [&](int v) {
    const int own =
        v < nvm ? static_cast<int>(std::upper_bound(vbase.begin(), vbase.end(), v) - vbase.begin()) - 1 : -1;
    const Crossing* x = v >= nvm ? &xs[v - nvm] : nullptr;
    for (int k = 0; k < n_; ++k) {
      const MappedShapes& map = hosts_[k]->map;
      auto put = [&](auto&& position) {
        for (size_t s = 0; s < map.shapes.size(); ++s) out.shapes[shape_base[k] + s][v] = position(map.shapes[s]);
      };
      if (own == k) {
        put([&](const std::vector<Vec3>& shape) { return shape[v - vbase[k]]; });
      } else if (x && (x->map[0] == k || x->map[1] == k)) {
        const int here = x->map[0] == k ? 0 : 1;
        const Arc a = hosts_[k]->arc(x->edge[here]), b = hosts_[x->map[1 - here]]->arc(x->edge[1 - here]);
        const double t = crossing_parameter(a, b);
        const Edge& ed = hosts_[k]->topo.edges[x->edge[here]];
        put([&](const std::vector<Vec3>& shape) { return shape[ed.v0] + t * (shape[ed.v1] - shape[ed.v0]); });
      } else {
        const Tri& t = map.triangles[cell_triangle[k][vertex_cell[v]]];
        const Vec3 w =
            chord_barycentric(map.directions[t[0]], map.directions[t[1]], map.directions[t[2]], out.directions[v]);
        put([&](const std::vector<Vec3>& shape) {
          return w[0] * shape[t[0]] + w[1] * shape[t[1]] + w[2] * shape[t[2]];
        });
      }
    }
  });
  return out;
}

}  // namespace

MappedShapes overlay(std::span<const MappedShapes> maps, OverlaySchedule schedule, OverlayStats* stats,
                     double max_vertices) {
  if (maps.empty()) throw InvalidInput("overlay: no maps");
  const int n = static_cast<int>(maps.size());
  std::vector<int> sizes;
  for (const MappedShapes& m : maps) sizes.push_back(static_cast<int>(m.directions.size()));
  require_supermesh_within(sizes, max_vertices);
  Arrangement arrangement(maps);
  OverlayStats st;
  // One pass: crosses `pairs`, adds them to the edge lists, reports the groups' sizes.
  auto pass = [&](const std::vector<std::pair<int, int>>& pairs, const std::vector<std::vector<int>>& groups) {
    Stopwatch watch;
    OverlayPass p;
    p.merges = static_cast<int>(groups.size());
    p.crossings = arrangement.cross(pairs);
    for (const auto& g : groups) {
      double vertices = 0;
      for (size_t a = 0; a < g.size(); ++a) {
        vertices += arrangement.map_vertices(g[a]);
        for (size_t b = a + 1; b < g.size(); ++b)
          vertices += arrangement.pair_crossings(std::min(g[a], g[b]), std::max(g[a], g[b]));
      }
      require_supermesh_vertices(vertices, max_vertices);  // before the edge lists grow
      p.vertices.push_back(static_cast<int>(vertices));
    }
    arrangement.add_to_lists(pairs, schedule == OverlaySchedule::pairwise);
    st.crossings += p.crossings;
    p.seconds = watch.lap();
    st.passes.push_back(std::move(p));
  };
  if (schedule == OverlaySchedule::direct) {
    std::vector<std::pair<int, int>> pairs;
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i) {
      all[i] = i;
      for (int j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
    }
    if (n > 1) pass(pairs, {all});
  } else {
    std::vector<std::vector<int>> groups(n);
    for (int m = 0; m < n; ++m) groups[m] = {m};
    while (groups.size() > 1) {
      std::vector<std::pair<int, int>> pairs;
      std::vector<std::vector<int>> merged;
      for (size_t g = 0; g + 1 < groups.size(); g += 2) {
        for (int i : groups[g])
          for (int j : groups[g + 1]) pairs.push_back(std::minmax(i, j));
        merged.push_back(groups[g]);
        merged.back().insert(merged.back().end(), groups[g + 1].begin(), groups[g + 1].end());
      }
      pass(pairs, merged);
      if (groups.size() % 2) merged.push_back(groups.back());  // the odd one waits for the next pass
      groups = std::move(merged);
    }
  }
  MappedShapes out = arrangement.build();
  st.degenerate_tests = arrangement.degenerate_tests();
  if (stats) *stats = std::move(st);
  return out;
}

MappedShapes overlay(const MappedShapes& a, const MappedShapes& b, OverlayStats* stats) {
  const std::vector<MappedShapes> maps = {a, b};
  return overlay(maps, OverlaySchedule::direct, stats);
}

}  // namespace mm
