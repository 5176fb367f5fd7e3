#include "multimorph/compat/remesh.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/topology.h"

namespace mm {

namespace {

// The surface point at a located direction: the face's corners with the same barycentric coordinates.
Vec3 interpolate(const TriMesh& mesh, const SphereLocation& l) {
  const Tri& t = mesh.triangles[l.face];
  return l.bary[0] * mesh.positions[t[0]] + l.bary[1] * mesh.positions[t[1]] + l.bary[2] * mesh.positions[t[2]];
}

}  // namespace

std::vector<Vec3> sample_surface(const MappedSurface& surface, const SphereLocator& locator,
                                 const std::vector<Vec3>& directions) {
  const auto locations = locator.locate(directions);
  std::vector<Vec3> points(directions.size());
  tbb::parallel_for(size_t{0}, directions.size(), [&](size_t i) { points[i] = interpolate(*surface.mesh, locations[i]); });
  return points;
}

namespace detail {

Vec3 surface_point(const TriMesh& mesh, const SphereLocator& locator, const Vec3& d) {
  return interpolate(mesh, locator.locate(d));
}

std::vector<std::vector<int>> faces_at_vertices(const std::vector<Tri>& triangles, int num_vertices) {
  std::vector<std::vector<int>> faces(num_vertices);
  for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
    for (int x : triangles[f]) faces[x].push_back(f);
  return faces;
}

double ring_deviation(const TriMesh& mesh, const SphereLocator& locator, const std::vector<Tri>& triangles,
                      const std::vector<int>& faces, int v, const std::vector<Vec3>& directions,
                      const std::vector<Vec3>& positions) {
  double worst = 0;
  for (int f : faces) {
    const Tri& t = triangles[f];
    worst = std::max(worst, ((positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3 -
                             surface_point(mesh, locator, directions[t[0]] + directions[t[1]] + directions[t[2]])).norm());
    for (int x : t)
      if (x != v)
        worst = std::max(worst, ((positions[v] + positions[x]) / 2 - surface_point(mesh, locator, directions[v] + directions[x])).norm());
  }
  return worst;
}

bool ring_positive(const std::vector<Tri>& triangles, const std::vector<int>& faces, const std::vector<Vec3>& directions) {
  for (int f : faces) {
    const Tri& t = triangles[f];
    if (orientation_on_sphere(directions[t[0]], directions[t[1]], directions[t[2]]) <= 0) return false;
  }
  return true;
}

bool ring_nondegenerate(const std::vector<Tri>& triangles, const std::vector<int>& faces, const std::vector<Vec3>& positions) {
  for (int f : faces) {
    const Vec3 &a = positions[triangles[f][0]], &b = positions[triangles[f][1]], &c = positions[triangles[f][2]];
    const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!((b - a).cross(c - a).norm() > 1e-6 * longest)) return false;
  }
  return true;
}

}  // namespace detail

TriMesh remesh(const MappedSurface& surface, const SphereGrid& grid) {
  const SphereLocator locator(surface.mesh->triangles, *surface.directions);
  return {sample_surface(surface, locator, grid.directions), grid.triangles};
}

namespace {

// normal_agreement of one face with corners (a, b, c) over a surface face of unit normal n.
double agreement_of(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n) {
  const Vec3 m = (b - a).cross(c - a);
  return m.squaredNorm() > 0 ? std::clamp(m.normalized().dot(n), -1.0, 1.0) : 1.0;
}

}  // namespace

std::vector<double> normal_agreement(const TriMesh& input, const SphereLocator& locator, const std::vector<Tri>& triangles,
                                     const std::vector<Vec3>& positions, const std::vector<Vec3>& directions) {
  const std::vector<Vec3> input_normals = face_normals(input);
  std::vector<Vec3> centres(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f)
    centres[f] = directions[triangles[f][0]] + directions[triangles[f][1]] + directions[triangles[f][2]];
  const auto where = locator.locate(centres);
  std::vector<double> result(triangles.size());
  tbb::parallel_for(size_t{0}, triangles.size(), [&](size_t f) {
    const Tri& t = triangles[f];
    result[f] = agreement_of(positions[t[0]], positions[t[1]], positions[t[2]], input_normals[where[f].face]);
  });
  return result;
}

namespace {

// The fold repair's view of one vertex's faces: how many fold, and how close the worst is to folding.
struct RingScore {
  int folded = 0;
  double worst = 1.0;
  [[nodiscard]] bool better_than(const RingScore& o) const {
    return folded < o.folded || (folded == o.folded && worst > o.worst + 1e-9);
  }
};

}  // namespace

FoldRepairReport repair_folds(const MappedSurface& surface, const SphereLocator& locator, const std::vector<Tri>& triangles,
                              double tolerance, std::vector<Vec3>& directions, std::vector<Vec3>& positions) {
  constexpr int kRounds = 10;
  const TriMesh& input = *surface.mesh;
  const std::vector<Vec3> input_normals = face_normals(input);
  const int nv = static_cast<int>(directions.size());
  std::vector<double> agreement = normal_agreement(input, locator, triangles, positions, directions);
  FoldRepairReport r;
  for (double a : agreement) r.folded_before += a < kFoldCosine;
  r.folded_after = r.folded_before;
  if (r.folded_before == 0) return r;

  const std::vector<std::vector<int>> faces_of = detail::faces_at_vertices(triangles, nv);
  // A vertex stays nearer its grid direction than its nearest grid neighbour (cosine of that angle).
  const std::vector<Vec3> grid_directions = directions;
  std::vector<double> reach(nv, -1.0);
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const double c = grid_directions[t[k]].dot(grid_directions[t[(k + 1) % 3]]);
      reach[t[k]] = std::max(reach[t[k]], c);
      reach[t[(k + 1) % 3]] = std::max(reach[t[(k + 1) % 3]], c);
    }
  const auto surface_point = [&](const Vec3& d) { return detail::surface_point(input, locator, d); };
  const auto face_agreement = [&](int f) {
    const Tri& t = triangles[f];
    const SphereLocation l = locator.locate(directions[t[0]] + directions[t[1]] + directions[t[2]]);
    return agreement_of(positions[t[0]], positions[t[1]], positions[t[2]], input_normals[l.face]);
  };
  const auto ring_deviation = [&](int v) {
    return detail::ring_deviation(input, locator, triangles, faces_of[v], v, directions, positions);
  };
  // The ring's faces with vertex v at direction d (surface point p), or nothing when d would flip a
  // grid triangle or make a remesh face degenerate.
  const auto try_ring = [&](int v, const Vec3& d, const Vec3& p, std::vector<double>& out) -> std::optional<RingScore> {
    const Vec3 d0 = directions[v], p0 = positions[v];
    directions[v] = d, positions[v] = p;
    std::optional<RingScore> s;
    if (detail::ring_positive(triangles, faces_of[v], directions) && detail::ring_nondegenerate(triangles, faces_of[v], positions)) {
      s.emplace();
      out.clear();
      for (int f : faces_of[v]) {
        out.push_back(face_agreement(f));
        s->folded += out.back() < kFoldCosine;
        s->worst = std::min(s->worst, out.back());
      }
    }
    directions[v] = d0, positions[v] = p0;
    return s;
  };

  struct Candidate {
    RingScore score;
    Vec3 direction, position;
    std::vector<double> agreement;
  };
  std::vector<Candidate> better;
  std::vector<double> scratch;
  std::vector<int> stamp(nv, -1);
  for (int round = 0; round < kRounds && r.folded_after > 0; ++round) {
    std::vector<int> todo;
    for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
      if (agreement[f] < kFoldCosine)
        for (int x : triangles[f])
          if (stamp[x] != round) stamp[x] = round, todo.push_back(x);
    bool improved = false;
    for (int v : todo) {
      RingScore current;
      for (int f : faces_of[v]) current.folded += agreement[f] < kFoldCosine, current.worst = std::min(current.worst, agreement[f]);
      if (current.folded == 0) continue;
      // Candidates: towards each neighbour (the corner after v in each face of its fan) and towards
      // the ring's centre, at three distances.
      std::vector<Vec3> targets;
      Vec3 centre = Vec3::Zero();
      for (int f : faces_of[v]) {
        const Tri& t = triangles[f];
        const Vec3& next = directions[t[0] == v ? t[1] : t[1] == v ? t[2] : t[0]];
        targets.push_back(next), centre += next;
      }
      targets.push_back(centre.normalized());
      better.clear();
      for (const Vec3& target : targets)
        for (double step : {0.1, 0.25, 0.5}) {
          const Vec3 d = (directions[v] + step * (target - directions[v])).normalized();
          if (d.dot(grid_directions[v]) < reach[v]) continue;
          const Vec3 p = surface_point(d);
          if (const auto s = try_ring(v, d, p, scratch); s && s->better_than(current)) better.push_back({*s, d, p, scratch});
        }
      // The best of them that keeps the ring as close to the surface as `tolerance`, or as it was.
      std::sort(better.begin(), better.end(), [](const Candidate& a, const Candidate& b) { return a.score.better_than(b.score); });
      const double allowed = std::max(tolerance, ring_deviation(v));
      const Vec3 d0 = directions[v], p0 = positions[v];
      for (const Candidate& c : better) {
        directions[v] = c.direction, positions[v] = c.position;
        if (ring_deviation(v) <= allowed) {
          for (size_t k = 0; k < faces_of[v].size(); ++k) agreement[faces_of[v][k]] = c.agreement[k];
          ++r.moved;
          improved = true;
          break;
        }
        directions[v] = d0, positions[v] = p0;
      }
    }
    r.folded_after = 0;
    for (double a : agreement) r.folded_after += a < kFoldCosine;
    if (!improved) break;
  }
  for (int f = 0; f < static_cast<int>(agreement.size()); ++f)
    if (agreement[f] < kFoldCosine) r.still_folded.push_back(f);
  return r;
}

namespace {

std::uint64_t edge_key(int a, int b) {
  return static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint32_t>(std::max(a, b));
}

// Index (0..2) of the edge (k, k+1) that is longest on the sphere; ties broken by the edge key so
// that both triangles of an edge agree on what they see.
int longest_edge(const SphereGrid& g, const Tri& t) {
  int best = 0;
  double best_len = -1.0;
  std::uint64_t best_key = 0;
  for (int k = 0; k < 3; ++k) {
    const double len = (g.directions[t[k]] - g.directions[t[(k + 1) % 3]]).squaredNorm();
    const std::uint64_t key = edge_key(t[k], t[(k + 1) % 3]);
    if (len > best_len || (len == best_len && key > best_key)) best = k, best_len = len, best_key = key;
  }
  return best;
}

// One pass of conforming bisection: splits the longest edge of every marked triangle, plus the
// closure that keeps the mesh conforming (a triangle with any split edge also splits its longest).
void bisect(SphereGrid& g, const std::vector<char>& marked) {
  std::unordered_map<std::uint64_t, int> midpoint;  // split edges -> new vertex (-1 until made)
  std::vector<int> work;
  const int nf = static_cast<int>(g.triangles.size());
  const MeshTopology topo = build_topology(g.mesh());
  auto mark = [&](int f, int k) {
    const Tri& t = g.triangles[f];
    if (midpoint.try_emplace(edge_key(t[k], t[(k + 1) % 3]), -1).second) {
      work.push_back(f);
      const int tw = topo.twin[3 * f + k];
      if (tw >= 0) work.push_back(tw / 3);
    }
  };
  for (int f = 0; f < nf; ++f)
    if (marked[f]) mark(f, longest_edge(g, g.triangles[f]));
  while (!work.empty()) {  // closure
    const int f = work.back();
    work.pop_back();
    const Tri& t = g.triangles[f];
    const int k = longest_edge(g, t);
    bool any = false;
    for (int e = 0; e < 3; ++e) any |= midpoint.count(edge_key(t[e], t[(e + 1) % 3])) > 0;
    if (any) mark(f, k);
  }
  auto mid = [&](int a, int b) {
    int& m = midpoint.at(edge_key(a, b));
    if (m < 0) {
      m = static_cast<int>(g.directions.size());
      g.directions.push_back((g.directions[a] + g.directions[b]).normalized());
    }
    return m;
  };
  auto is_split = [&](int a, int b) { return midpoint.count(edge_key(a, b)) > 0; };
  // Split (p0,p1,p2) at edge (p_i, p_i+1): children (p_i, m, p_i+2) and (m, p_i+1, p_i+2), both
  // with the parent's orientation.
  std::vector<Tri> out;
  out.reserve(g.triangles.size() * 2);
  auto split_child = [&](const Tri& t) {
    // A child of a longest-edge split has at most one split original edge: (t[1], t[2]) or (t[2], t[0]).
    for (int k = 1; k <= 2; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      if (is_split(a, b)) {
        const int m = mid(a, b);
        out.push_back({a, m, c});
        out.push_back({m, b, c});
        return;
      }
    }
    out.push_back(t);
  };
  for (int f = 0; f < nf; ++f) {
    const Tri t = g.triangles[f];
    const int k = longest_edge(g, t);
    const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
    if (!is_split(a, b)) {
      out.push_back(t);
      continue;
    }
    const int m = mid(a, b);
    split_child({a, m, c});  // edges a-m, m-c, c-a (original)
    split_child({m, b, c});  // edges m-b, b-c (original), c-m
  }
  g.triangles = std::move(out);
}

}  // namespace

SphereGrid adaptive_grid(const std::vector<MappedSurface>& surfaces, const GridSpec& spec, AdaptiveGridReport* report,
                         const ProgressCallback& progress, bool refine_folds) {
  constexpr int kFoldRounds = 2;  // measured: 4 rounds leave 13 folded faces on 22 shapes, 2 leave 19, at 2/3 of the time
  if (surfaces.empty()) throw InvalidInput("adaptive grid needs at least one surface");
  SphereGrid g = ico_grid(spec.start_level);
  g.name = spec.name;
  std::vector<SphereLocator> locators;
  std::vector<double> diagonal;
  for (const MappedSurface& s : surfaces) {
    locators.emplace_back(s.mesh->triangles, *s.directions);
    diagonal.push_back(std::max(1e-300, bounding_box(*s.mesh).diagonal()));
  }
  AdaptiveGridReport r;
  for (;; ++r.passes) {
    const int nf = static_cast<int>(g.triangles.size());
    std::vector<double> error(nf, 0.0);  // worst relative deviation per grid triangle
    const SphereLocator grid_locator(g.triangles, g.directions);
    for (size_t i = 0; i < surfaces.size(); ++i) {
      const auto remeshed = sample_surface(surfaces[i], locators[i], g.directions);
      const double inv_diag = 1.0 / diagonal[i];
      // (1) the input's own vertices against the remesh triangle that covers them
      const auto where = grid_locator.locate(*surfaces[i].directions);
      for (size_t v = 0; v < where.size(); ++v) {
        const Tri& t = g.triangles[where[v].face];
        const Vec3& w = where[v].bary;
        const Vec3 approx = w[0] * remeshed[t[0]] + w[1] * remeshed[t[1]] + w[2] * remeshed[t[2]];
        const double e = (approx - surfaces[i].mesh->positions[v]).norm() * inv_diag;
        error[where[v].face] = std::max(error[where[v].face], e);
      }
      // (2) edge midpoints: the surface there against the chord of the remesh edge
      std::vector<Vec3> mids(3 * static_cast<size_t>(nf));
      for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
          mids[3 * f + k] = g.directions[g.triangles[f][k]] + g.directions[g.triangles[f][(k + 1) % 3]];
      const auto on_surface = sample_surface(surfaces[i], locators[i], mids);
      for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
          const Vec3 chord = 0.5 * (remeshed[g.triangles[f][k]] + remeshed[g.triangles[f][(k + 1) % 3]]);
          error[f] = std::max(error[f], (chord - on_surface[3 * f + k]).norm() * inv_diag);
        }
    }
    r.worst_error = *std::max_element(error.begin(), error.end());
    std::vector<int> over;
    for (int f = 0; f < nf; ++f)
      if (error[f] > spec.epsilon) over.push_back(f);
    r.reached_tolerance = over.empty();
    const int room = spec.max_vertices - static_cast<int>(g.directions.size());
    if (over.empty() && refine_folds && room > 0 && r.fold_rounds < kFoldRounds) {
      // (3) within tolerance: split where a remesh stays folded after its repair. Such a fold is a
      // grid triangle spanning a detail (a finger tip, an ear's edge) that bisection can resolve;
      // what survives kFoldRounds splits is left to the report.
      std::vector<FoldRepairReport> repairs(surfaces.size());
      tbb::parallel_for(size_t{0}, surfaces.size(), [&](size_t i) {
        std::vector<Vec3> directions = g.directions;
        std::vector<Vec3> positions = sample_surface(surfaces[i], locators[i], g.directions);
        repairs[i] = repair_folds(surfaces[i], locators[i], g.triangles, spec.epsilon * diagonal[i], directions, positions);
      });
      std::vector<char> folded(nf, 0);
      for (const FoldRepairReport& repair : repairs)
        for (int f : repair.still_folded) folded[f] = 1;
      for (int f = 0; f < nf; ++f)
        if (folded[f]) over.push_back(f);
      if (!over.empty()) ++r.fold_rounds;
    }
    report_progress(progress, "adaptive grid", std::min(1.0, g.directions.size() / double(spec.max_vertices)));
    if (over.empty() || room <= 0) break;
    // Near the budget, split the worst first (closure adds roughly as many vertices again).
    const size_t budget = std::max<size_t>(1, static_cast<size_t>(room) / 2);
    if (over.size() > budget) {
      std::nth_element(over.begin(), over.begin() + budget, over.end(),
                       [&](int a, int b) { return error[a] > error[b]; });
      over.resize(budget);
    }
    std::vector<char> marked(nf, 0);
    for (int f : over) marked[f] = 1;
    bisect(g, marked);
  }
  if (report) *report = r;
  return g;
}

}  // namespace mm
