// Half-edge collapse simplification down to a tetrahedron (detail/collapse_hierarchy.h): the coarse
// end of the progressive sphere map (Praun & Hoppe 2003). Collapses never move a vertex, so the
// hierarchy depends on the geometry only through the order chosen.
#include "multimorph/param/detail/collapse_hierarchy.h"

#include <algorithm>

#include "multimorph/core/errors.h"

namespace mm::detail {
namespace {

constexpr int kMaxDegree = 12;     // quality phase of the simplification
constexpr double kSliver = 0.015;  // strict simplification: no new face with 2√3|n|/Σl² (quality) < 0.05

Vec3 face_normal(const std::vector<Vec3>& p, const Tri& t) { return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]); }

}  // namespace

CollapseHierarchy CollapseHierarchy::build(const TriMesh& mesh) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  const std::vector<Vec3>& P = mesh.positions;
  CollapseHierarchy h;
  h.num_vertices = nv;
  std::vector<Tri> tris = mesh.triangles;
  std::vector<std::vector<int>> vf(nv);
  for (int f = 0; f < nf; ++f)
    for (int x : tris[f]) vf[x].push_back(f);
  std::vector<char> face_alive(nf, 1), vert_alive(nv, 1);
  std::vector<int> stamp(nv, 0), seen(nv, 0);
  int clock = 0, alive = nv;

  auto try_collapse = [&](int u, int v, bool strict) -> bool {
    if (!vert_alive[u] || !vert_alive[v] || alive <= 4) return false;
    int dead[2] = {-1, -1}, nd = 0;
    for (int f : vf[u])
      if (contains(tris[f], v)) {
        if (nd < 2) dead[nd] = f;
        ++nd;
      }
    if (nd != 2) return false;
    if (strict && static_cast<int>(vf[u].size() + vf[v].size()) - 4 > kMaxDegree) return false;
    // Link condition: u and v share exactly the two neighbours opposite edge uv.
    ++clock;
    for (int f : vf[u])
      for (int x : tris[f])
        if (x != u) stamp[x] = clock;
    int common = 0;
    for (int f : vf[v])
      for (int x : tris[f])
        if (x != v && x != u && stamp[x] == clock && seen[x] != clock) {
          seen[x] = clock;
          ++common;
        }
    if (common != 2) return false;
    if (strict) {
      for (int f : vf[u]) {
        if (f == dead[0] || f == dead[1]) continue;
        Tri t = tris[f];
        const Vec3 n0 = face_normal(P, t);
        t[slot_of(t, u)] = v;
        const Vec3 n1 = face_normal(P, t);
        const double l2 =
            (P[t[1]] - P[t[0]]).squaredNorm() + (P[t[2]] - P[t[1]]).squaredNorm() + (P[t[0]] - P[t[2]]).squaredNorm();
        if (!(n1.norm() > kSliver * l2)) return false;                                   // a sliver
        if (n0.norm() > 0 && !(n0.dot(n1) > 0.5 * n0.norm() * n1.norm())) return false;  // a fold
      }
    }
    CollapseRecord r;
    r.u = u;
    r.v = v;
    r.dead[0] = dead[0];
    r.dead[1] = dead[1];
    r.moved_begin = static_cast<int>(h.moved_faces.size());
    for (int f : dead) {
      face_alive[f] = 0;
      for (int x : tris[f])
        if (x != u) vf[x].erase(std::find(vf[x].begin(), vf[x].end(), f));
    }
    for (int f : vf[u]) {
      if (f == dead[0] || f == dead[1]) continue;
      tris[f][slot_of(tris[f], u)] = v;
      vf[v].push_back(f);
      h.moved_faces.push_back(f);
    }
    r.moved_end = static_cast<int>(h.moved_faces.size());
    vf[u].clear();
    vert_alive[u] = 0;
    --alive;
    h.records.push_back(r);
    return true;
  };

  // Rounds: the current edges, shortest first (half-edge collapses never move a vertex, so an
  // edge's length is fixed); edges made by a round wait for the next.
  struct Candidate {
    float cost;
    int a, b;
  };
  std::vector<Candidate> candidates;
  bool strict = true;
  while (alive > 4) {
    candidates.clear();
    for (int f = 0; f < nf; ++f)
      if (face_alive[f])
        for (int k = 0; k < 3; ++k) {
          const int a = tris[f][k], b = tris[f][(k + 1) % 3];
          if (a < b) candidates.push_back({static_cast<float>((P[a] - P[b]).squaredNorm()), a, b});
        }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
      return x.cost < y.cost || (x.cost == y.cost && (x.a < y.a || (x.a == y.a && x.b < y.b)));
    });
    int done = 0;
    for (const Candidate& c : candidates) {
      if (alive <= 4) break;
      // Remove the endpoint of lower degree: the kept vertex's degree grows less often past the limit.
      const bool a_first = vf[c.a].size() <= vf[c.b].size();
      const int u = a_first ? c.a : c.b, v = a_first ? c.b : c.a;
      if (try_collapse(u, v, strict) || try_collapse(v, u, strict)) ++done;
    }
    if (strict && done < std::max(8, alive / 50)) {
      strict = false;
      h.relaxed_from = static_cast<int>(h.records.size());
    } else if (!strict && done == 0) {
      // Every sphere triangulation but the tetrahedron has a collapsible edge (Steinitz).
      throw SolverError("mesh simplification stalled at " + std::to_string(alive) + " vertices");
    }
  }
  h.base_triangles = std::move(tris);
  h.base_alive = std::move(face_alive);
  return h;
}

}  // namespace mm::detail
