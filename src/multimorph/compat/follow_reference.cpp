// Method A's correspondence for registered inputs: remesh vertices moved onto matched surface points.
#include "multimorph/compat/follow_reference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/compat/detail/vertices_under.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/core/normals.h"
#include "multimorph/measure/distance.h"

namespace mm {

FollowReport follow_reference(const MappedSurface& surface, const SphereLocator& locator,
                              const std::vector<Tri>& triangles, const std::vector<Vec3>& placed,
                              const std::vector<Vec3>& reference_positions, double max_distance, double tolerance,
                              std::vector<Vec3>& directions, std::vector<Vec3>& positions,
                              const std::vector<char>& pinned, std::vector<char>* stuck, int rounds) {
  // A blocked vertex tries 1, ½, … 1/64 of the way, and the faces a move takes are checked at three
  // more points each (ring_inner_deviation). Measured on the correspondence benchmark against steps
  // to ⅛ checked at face centres and edge midpoints only: mean error 1.954 → 1.925 % (the camel's
  // re-triangulated copy 0.295 → 0.273 %), the remeshes' mean Hausdorff 0.351 → 0.347 %; the small
  // steps without the inner points took the bent and stretched camel's remeshes to 0.39–0.41 %.
  constexpr int kSteps = 7;
  // A move is checked at a few points of each face only, so the faces it leaves at the full
  // tolerance stray further between them: ¾ of it keeps the remesh as close as before (measured).
  constexpr double kToleranceShare = 0.75;
  const TriMesh& input = *surface.mesh;
  const std::vector<Vec3>& map = *surface.directions;
  const TriMesh on_reference{placed, input.triangles};
  const ClosestPointQuery query(on_reference);
  const int nv = static_cast<int>(directions.size());

  // Each vertex's target: the map direction of the input point placed nearest the reference's vertex.
  std::vector<std::optional<Vec3>> target(nv);
  tbb::parallel_for(0, nv, [&](int v) {
    if (!pinned.empty() && pinned[v]) return;
    const auto hit = query.closest(reference_positions[v]);
    if (!(hit.distance <= max_distance)) return;
    const Tri& t = input.triangles[hit.face];
    const Vec3 bary = face_barycentric(on_reference, hit.face, hit.point);
    const Vec3 d = bary[0] * map[t[0]] + bary[1] * map[t[1]] + bary[2] * map[t[2]];
    if (d.squaredNorm() > 0) target[v] = d.normalized();
  });

  FollowReport r;
  for (const auto& t : target) r.matched += t.has_value();
  const std::vector<std::vector<int>> faces_of = detail::faces_at_vertices(triangles, nv);
  const std::vector<Vec3> input_normals = face_normals(input);
  detail::VerticesUnder under(input, map, triangles, directions);
  std::vector<double> agreement = normal_agreement(input, locator, triangles, positions, directions);
  const auto face_agreement = [&](int f) {
    return detail::face_agreement(locator, input_normals, triangles, f, directions, positions);
  };
  std::vector<char> done(nv, 0);
  // A try depends only on the vertex's ring, so one that failed is tried again only once its ring
  // changed: `changed` and `tried` hold the phase (round and set) of a vertex's last move and try.
  std::vector<int> changed(nv, -1), tried(nv, -1);
  const auto ring_changed = [&](int v) {
    for (int f : faces_of[v])
      for (int u : triangles[f])
        if (changed[u] >= tried[v]) return true;  // equal: v itself moved at that try
    return false;
  };
  const auto try_move = [&](int v, int phase, std::vector<double>& ring, std::vector<std::pair<int, int>>& sorted) {
    tried[v] = phase;
    const Vec3 d0 = directions[v], p0 = positions[v];
    int folded = 0;
    for (int f : faces_of[v]) folded += agreement[f] < kFoldCosine;
    const auto inner_deviation = [&] {
      return detail::ring_inner_deviation(input, locator, triangles, faces_of[v], directions, positions);
    };
    const double allowed = std::max(
        {kToleranceShare * tolerance,
         detail::ring_deviation(input, locator, triangles, faces_of[v], v, directions, positions), inner_deviation()});
    // The input's own vertices under the star (the adaptive grid's first measure): the faces' sample
    // points above can miss a tip narrower than a face, which a move would then cut.
    const double vertices_allowed = std::max(tolerance, under.deviation(faces_of[v], directions, positions));
    for (int halvings = 0; halvings < kSteps; ++halvings) {
      const double step = std::ldexp(1.0, -halvings);
      const Vec3 d = step == 1.0 ? *target[v] : (d0 + step * (*target[v] - d0)).normalized();
      directions[v] = d;
      positions[v] = detail::surface_point(input, locator, d);
      if (detail::ring_positive(triangles, faces_of[v], directions) &&
          detail::ring_nondegenerate(triangles, faces_of[v], positions)) {
        ring.clear();
        int now = 0;
        for (int f : faces_of[v]) ring.push_back(face_agreement(f)), now += ring.back() < kFoldCosine;
        sorted.clear();
        if (now <= folded &&
            detail::ring_deviation(input, locator, triangles, faces_of[v], v, directions, positions) <= allowed &&
            inner_deviation() <= allowed &&
            under.deviation(faces_of[v], directions, positions, &sorted) <= vertices_allowed) {
          under.resort(faces_of[v], sorted);
          for (size_t k = 0; k < ring.size(); ++k) agreement[faces_of[v][k]] = ring[k];
          done[v] = step == 1.0;
          changed[v] = phase;
          return true;
        }
      }
      directions[v] = d0, positions[v] = p0;
    }
    return false;
  };
  // Gauss-Seidel rounds over independent sets (each set's moves in parallel): a vertex blocked by a
  // neighbour not yet moved gets there in a later set or round.
  const std::vector<std::vector<int>> sets = detail::independent_sets(triangles, faces_of);
  for (int round = 0, phase = 0; round < rounds; ++round) {
    std::atomic<bool> moved = false;
    for (const std::vector<int>& set : sets) {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, set.size(), 256), [&](const tbb::blocked_range<size_t>& range) {
        std::vector<double> ring;
        std::vector<std::pair<int, int>> sorted;
        for (size_t k = range.begin(); k != range.end(); ++k) {
          const int v = set[k];
          if (target[v] && !done[v] && ring_changed(v) && try_move(v, phase, ring, sorted))
            moved.store(true, std::memory_order_relaxed);
        }
      });
      ++phase;
    }
    if (!moved) break;
  }
  for (char d : done) r.reached += d;
  if (stuck) {
    stuck->assign(nv, 0);
    for (int v = 0; v < nv; ++v) (*stuck)[v] = target[v] && !done[v];
  }
  return r;
}

void relax_remesh(const MappedSurface& surface, const SphereLocator& locator, const std::vector<Tri>& triangles,
                  int rounds, double max_distance, double tolerance, std::vector<Vec3>& directions,
                  std::vector<Vec3>& positions, const std::vector<char>& pinned) {
  const int nv = static_cast<int>(directions.size());
  const std::vector<std::vector<int>> faces_of = detail::faces_at_vertices(triangles, nv);
  std::vector<Vec3> centroids(nv);
  for (int round = 0; round < rounds; ++round) {
    tbb::parallel_for(0, nv, [&](int v) {
      Vec3 sum = Vec3::Zero();
      for (int f : faces_of[v]) {  // each neighbour once: the corner after v in each face of its fan
        const Tri& t = triangles[f];
        sum += positions[t[0] == v ? t[1] : t[1] == v ? t[2] : t[0]];
      }
      centroids[v] = sum / static_cast<double>(std::max<size_t>(faces_of[v].size(), 1));
    });
    // One round of moves: further rounds towards the same centroids took 3x the time (the man's
    // copy: 0.6 s a call against 0.24 s) and moved the correspondence benchmark's means by 0.002 %.
    const FollowReport moved = follow_reference(surface, locator, triangles, surface.mesh->positions, centroids,
                                                max_distance, tolerance, directions, positions, pinned, nullptr, 1);
    if (moved.reached == 0) break;
  }
}

}  // namespace mm
