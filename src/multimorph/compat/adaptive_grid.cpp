// The adaptive grid: an icosphere refined by conforming longest-edge bisection where any input's
// remesh deviates from its surface (or stays folded).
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
  constexpr int kFoldRounds =
      2;  // measured: 4 rounds leave 13 folded faces on 22 shapes, 2 leave 19, at 2/3 of the time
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
