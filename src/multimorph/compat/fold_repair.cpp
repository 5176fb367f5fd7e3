// Fold repair: the vertices of folded remesh faces moved within their grid rings on the sphere.
#include "multimorph/compat/fold_repair.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {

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

FoldRepairReport repair_folds(const MappedSurface& surface, const SphereLocator& locator,
                              const std::vector<Tri>& triangles, double tolerance, std::vector<Vec3>& directions,
                              std::vector<Vec3>& positions, const std::vector<char>& pinned) {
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
    return detail::face_agreement(locator, input_normals, triangles, f, directions, positions);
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
    if (detail::ring_positive(triangles, faces_of[v], directions) &&
        detail::ring_nondegenerate(triangles, faces_of[v], positions)) {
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
          if (stamp[x] != round && (pinned.empty() || !pinned[x])) stamp[x] = round, todo.push_back(x);
    bool improved = false;
    for (int v : todo) {
      RingScore current;
      for (int f : faces_of[v])
        current.folded += agreement[f] < kFoldCosine, current.worst = std::min(current.worst, agreement[f]);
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
          if (const auto s = try_ring(v, d, p, scratch); s && s->better_than(current))
            better.push_back({*s, d, p, scratch});
        }
      // The best of them that keeps the ring as close to the surface as `tolerance`, or as it was.
      std::sort(better.begin(), better.end(),
                [](const Candidate& a, const Candidate& b) { return a.score.better_than(b.score); });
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

}  // namespace mm
