// The adaptive grid: an icosphere refined by conforming longest-edge bisection where any input's
// remesh deviates from its surface (or stays folded), the edges measured on the surfaces.
#include "multimorph/compat/adaptive_grid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/compat/fold_repair.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/topology.h"

namespace mm {

namespace {

std::uint64_t edge_key(int a, int b) {
  return static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint32_t>(std::max(a, b));
}

// Index (0..2) of the edge (k, k+1) of triangle f that is longest (`length`: per edge 3f + k, the
// same for both triangles of an edge); ties broken by the edge key so that both agree.
int longest_edge(const std::vector<double>& length, const std::vector<Tri>& triangles, int f) {
  const Tri& t = triangles[f];
  int best = 0;
  double best_len = -1.0;
  std::uint64_t best_key = 0;
  for (int k = 0; k < 3; ++k) {
    const double len = length[3 * f + k];
    const std::uint64_t key = edge_key(t[k], t[(k + 1) % 3]);
    if (len > best_len || (len == best_len && key > best_key)) best = k, best_len = len, best_key = key;
  }
  return best;
}

// Index (0..2) of the edge of `t` that is longest on the sphere.
int widest_on_sphere(const SphereGrid& g, const Tri& t) {
  int widest = 0;
  double width = -1;
  for (int k = 0; k < 3; ++k) {
    const double w = (g.directions[t[k]] - g.directions[t[(k + 1) % 3]]).squaredNorm();
    if (w > width) widest = k, width = w;
  }
  return widest;
}

// One pass of conforming bisection: splits edge split[f] of every triangle f that has one (>= 0),
// plus the closure that keeps the mesh conforming (a triangle with any split edge also splits its
// longest by `length`, edges indexed as in longest_edge). `since`: per triangle, the splits in its
// lineage since one at its widest edge on the sphere, carried to the children.
void bisect(SphereGrid& g, const std::vector<int>& split, const std::vector<double>& length, std::vector<int>& since) {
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
    if (split[f] >= 0) mark(f, split[f]);
  while (!work.empty()) {  // closure
    const int f = work.back();
    work.pop_back();
    const Tri& t = g.triangles[f];
    const int k = longest_edge(length, g.triangles, f);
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
  std::vector<int> out_since;
  out.reserve(g.triangles.size() * 2);
  auto split_child = [&](const Tri& t, int count) {
    // A child of a longest-edge split has at most one split original edge: (t[1], t[2]) or (t[2], t[0]).
    for (int k = 1; k <= 2; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      if (is_split(a, b)) {
        const int m = mid(a, b);
        const int n = widest_on_sphere(g, t) == k ? 0 : count + 1;
        out.push_back({a, m, c});
        out.push_back({m, b, c});
        out_since.insert(out_since.end(), 2, n);
        return;
      }
    }
    out.push_back(t);
    out_since.push_back(count);
  };
  for (int f = 0; f < nf; ++f) {
    const Tri t = g.triangles[f];
    const int k = longest_edge(length, g.triangles, f);
    const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
    if (!is_split(a, b)) {
      out.push_back(t);
      out_since.push_back(since[f]);
      continue;
    }
    const int m = mid(a, b);
    const int n = widest_on_sphere(g, t) == k ? 0 : since[f] + 1;
    split_child({a, m, c}, n);  // edges a-m, m-c, c-a (original)
    split_child({m, b, c}, n);  // edges m-b, b-c (original), c-m
  }
  g.triangles = std::move(out);
  since = std::move(out_since);
}

}  // namespace

SphereGrid adaptive_grid(const std::vector<MappedSurface>& surfaces, const GridSpec& spec, AdaptiveGridReport* report,
                         const ProgressCallback& progress, bool refine_folds) {
  constexpr int kFoldRounds =
      2;  // measured: 4 rounds leave 13 folded faces on 22 shapes, 2 leave 19, at 2/3 of the time
  // A split on the sphere where a triangle's error exceeds kUnresolved x its longest edge on the
  // surfaces, and after kLineage splits that were not (measured: 0.5 without the lineage bound
  // refined the CGAL meshes to the vertex budget; 0.25 with or without it gives the same grids).
  constexpr double kUnresolved = 0.25;
  constexpr int kLineage = 8;
  // Passes at most (a grid needs 10-30): refinement that stalls ends, short of the tolerance, as one
  // that runs out of vertices does, rather than adding a few vertices a pass for minutes.
  constexpr int kMaxPasses = 200;
  if (surfaces.empty()) throw InvalidInput("adaptive grid needs at least one surface");
  SphereGrid g = ico_grid(spec.start_level);
  g.name = spec.name;
  std::vector<int> since(g.triangles.size(), 0);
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
    // Each edge's length on the surfaces (the longest over the inputs, relative to each input's
    // diagonal), through the surface point at its midpoint (a chord alone misses a fold between).
    std::vector<double> edge_length(3 * static_cast<size_t>(nf), 0.0);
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
          const Vec3 &a = remeshed[g.triangles[f][k]], &b = remeshed[g.triangles[f][(k + 1) % 3]];
          const Vec3& m = on_surface[3 * f + k];
          error[f] = std::max(error[f], (0.5 * (a + b) - m).norm() * inv_diag);
          edge_length[3 * f + k] = std::max(edge_length[3 * f + k], ((a - m).norm() + (m - b).norm()) * inv_diag);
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
        repairs[i] =
            repair_folds(surfaces[i], locators[i], g.triangles, spec.epsilon * diagonal[i], directions, positions);
      });
      std::vector<char> folded(nf, 0);
      for (const FoldRepairReport& repair : repairs)
        for (int f : repair.still_folded) folded[f] = 1;
      for (int f = 0; f < nf; ++f)
        if (folded[f]) over.push_back(f);
      if (!over.empty()) ++r.fold_rounds;
    }
    report_progress(progress, "adaptive grid", std::min(1.0, g.directions.size() / double(spec.max_vertices)));
    if (over.empty() || room <= 0 || r.passes + 1 >= kMaxPasses) break;
    // Near the budget, split the worst first (closure adds roughly as many vertices again).
    const size_t budget = std::max<size_t>(1, static_cast<size_t>(room) / 2);
    if (over.size() > budget) {
      std::nth_element(over.begin(), over.begin() + budget, over.end(),
                       [&](int a, int b) { return error[a] > error[b]; });
      over.resize(budget);
    }
    // Each marked triangle splits its longest edge on the surfaces, so that its children are well
    // shaped there, not on the sphere; but its widest on the sphere where the surfaces' lengths do
    // not explain its error (a tip or fold inside it that its corners and edge midpoints miss) and
    // once in every kLineage + 1 splits of its lineage, so that it shrinks on the sphere as
    // sphere bisection does and the refinement ends.
    std::vector<int> split(nf, -1);
    for (int f : over) {
      const double longest = std::max({edge_length[3 * f], edge_length[3 * f + 1], edge_length[3 * f + 2]});
      split[f] = since[f] >= kLineage || error[f] > kUnresolved * longest ? widest_on_sphere(g, g.triangles[f])
                                                                          : longest_edge(edge_length, g.triangles, f);
    }
    bisect(g, split, edge_length, since);
  }
  if (report) *report = r;
  return g;
}

}  // namespace mm
