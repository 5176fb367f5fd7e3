#include "multimorph/compat/creases.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/compat/point_location.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/topology.h"

namespace mm {
namespace {

// The point of the great-arc segment (a, b) closest to the unit vector w.
Vec3 closest_on_arc(const Vec3& a, const Vec3& b, const Vec3& w) {
  const Vec3 n = a.cross(b).normalized();
  const Vec3 p = w - w.dot(n) * n;
  if (p.squaredNorm() > 0 && a.cross(p).dot(n) >= 0 && p.cross(b).dot(n) >= 0) return p.normalized();
  return w.dot(a) >= w.dot(b) ? a : b;
}

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

std::vector<char> snap_to_creases(const MappedSurface& surface, const SphereLocator& locator, const std::vector<Tri>& triangles,
                                  double crease_angle_deg, double tolerance, std::vector<Vec3>& directions,
                                  std::vector<Vec3>& positions, CreaseSnapReport* report) {
  const TriMesh& input = *surface.mesh;
  const std::vector<Vec3>& U = *surface.directions;
  CreaseSnapReport r;
  std::vector<char> snapped(directions.size(), 0);

  // The input's sharp edges, the sharp edges at each input vertex, and the creases: connected sets of
  // sharp edges (a cube's twelve edges are one), each decided on its own.
  const MeshTopology topo = build_topology(input);
  const std::vector<Vec3> normals = face_normals(input);
  const double cos_crease = std::cos(crease_angle_deg * std::numbers::pi / 180.0);
  std::vector<std::array<int, 2>> sharp;
  std::vector<std::vector<int>> sharp_at(input.num_vertices());
  for (const Edge& e : topo.edges) {
    const int h = e.halfedge, t = topo.twin[h];
    if (t < 0 || normals[h / 3].dot(normals[t / 3]) >= cos_crease) continue;
    sharp_at[e.v0].push_back(static_cast<int>(sharp.size()));
    sharp_at[e.v1].push_back(static_cast<int>(sharp.size()));
    sharp.push_back({e.v0, e.v1});
  }
  r.sharp_edges = static_cast<int>(sharp.size());
  std::vector<std::vector<int>> creases;  // sharp edges per crease
  {
    std::vector<int> parent(sharp.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (const std::vector<int>& at : sharp_at)
      for (size_t k = 1; k < at.size(); ++k) parent[find(parent, at[k])] = find(parent, at[0]);
    std::vector<int> crease_of(sharp.size(), -1);
    for (int s = 0; s < static_cast<int>(sharp.size()); ++s) {
      int& c = crease_of[find(parent, s)];
      if (c < 0) c = static_cast<int>(creases.size()), creases.emplace_back();
      creases[c].push_back(s);
    }
  }

  const MeshTopology grid = build_topology(TriMesh{directions, triangles});
  const std::vector<std::vector<int>> faces_at = detail::faces_at_vertices(triangles, static_cast<int>(directions.size()));
  // The point of the crease closest to grid vertex w: on sharp edge s or a sharp edge next to it.
  const auto closest_on_crease = [&](int w, int s) {
    Vec3 best = U[sharp[s][0]];
    for (int end : sharp[s])
      for (int e : sharp_at[end])
        if (const Vec3 c = closest_on_arc(U[sharp[e][0]], U[sharp[e][1]], directions[w]); c.dot(directions[w]) > best.dot(directions[w]))
          best = c;
    return best;
  };
  // Moves grid vertex v to direction d (and its surface point) unless a grid triangle at v would flip
  // or a remesh face degenerate (three corners on one straight crease).
  const auto move = [&](int v, const Vec3& d) {
    const Vec3 d0 = directions[v], p0 = positions[v];
    directions[v] = d;
    positions[v] = detail::surface_point(input, locator, d);
    if (detail::ring_positive(triangles, faces_at[v], directions) && detail::ring_nondegenerate(triangles, faces_at[v], positions))
      return true;
    directions[v] = d0, positions[v] = p0;
    return false;
  };
  // The mean and the largest ring_deviation of some vertices.
  const auto deviation = [&](const std::vector<int>& vertices) {
    double sum = 0, worst = 0;
    for (int v : vertices) {
      const double d = detail::ring_deviation(input, locator, triangles, faces_at[v], v, directions, positions);
      sum += d, worst = std::max(worst, d);
    }
    return std::pair{vertices.empty() ? 0.0 : sum / static_cast<double>(vertices.size()), worst};
  };
  // The grid triangle that contains direction d as the grid is now: the located one (on the grid as
  // it was) or one around its corners (a move is shorter than a grid edge).
  const auto start_triangle = [&](const SphereLocator& grid_locator, const Vec3& d) {
    const int located = grid_locator.locate(d).face;
    const auto contains = [&](int f) {
      const Tri& t = triangles[f];
      for (int k = 0; k < 3; ++k)
        if (orientation_on_sphere(directions[t[k]], directions[t[(k + 1) % 3]], d) < 0) return false;
      return true;
    };
    if (contains(located)) return located;
    for (int x : triangles[located])
      for (int f : faces_at[x])
        if (contains(f)) return f;
    return located;
  };
  // The grid edges that sharp edge s crosses on the grid as it is now, without a corner on its arc:
  // the corners not yet on a crease, nearer first (-1 for none).
  const auto crossings = [&](const SphereLocator& grid_locator, int s, std::vector<std::array<int, 3>>& out) {
    const Vec3 &a = U[sharp[s][0]], &b = U[sharp[s][1]];
    const Vec3 n = a.cross(b).normalized();
    const auto on_arc = [&](int v) { return snapped[v] && std::abs(directions[v].dot(n)) < 1e-9; };
    int f = start_triangle(grid_locator, a), entry = -1;
    for (size_t step = 0; step < triangles.size(); ++step) {
      const Tri& t = triangles[f];
      int exit = -1;
      for (int k = 0; k < 3 && exit < 0; ++k) {
        const int p = t[k], q = t[(k + 1) % 3];
        if (3 * f + k == entry || orientation_on_sphere(directions[p], directions[q], b) >= 0) continue;
        if (orientation_on_sphere(a, b, directions[p]) * orientation_on_sphere(a, b, directions[q]) <= 0) exit = k;
      }
      if (exit < 0) return;  // b is in this triangle (or a degenerate touch: nothing more to cross)
      int p = t[exit], q = t[(exit + 1) % 3];
      if (!on_arc(p) && !on_arc(q)) {
        if (std::abs(directions[p].dot(n)) > std::abs(directions[q].dot(n))) std::swap(p, q);
        if (snapped[p]) p = -1;
        if (snapped[q]) q = -1;
        if (p < 0) std::swap(p, q);
        if (p >= 0) out.push_back({p, q, s});
      }
      entry = grid.twin[3 * f + exit];
      if (entry < 0) return;
      f = entry / 3;
    }
  };

  // The sharp edges within three steps along the creases of sharp edge s.
  const auto nearby = [&](int s) {
    std::vector<int> out = {s};
    for (size_t begin = 0, step = 0; step < 3; ++step) {
      const size_t end = out.size();
      for (size_t k = begin; k < end; ++k)
        for (int x : sharp[out[k]])
          for (int e : sharp_at[x])
            if (std::find(out.begin(), out.end(), e) == out.end()) out.push_back(e);
      begin = end;
    }
    return out;
  };

  // Each crease in turn: its corners and ends (input vertices with other than two sharp edges) take
  // the nearest corner of their grid triangle that can move there (a cube's corner stays a corner);
  // every grid edge it crosses gets a corner on it, the nearer one where it can move, else the
  // farther. Two consecutive crossings lie on one grid triangle, so the vertices put on the crease
  // are joined by grid edges along it.
  std::vector<int> on_edge(directions.size(), -1);  // the sharp edge a vertex was put on
  std::vector<int> moved, touched;                  // this crease's moves, and whose faces they decide
  std::vector<Vec3> moved_from, moved_from_position;
  const auto put_on_crease = [&](int v, int s, const Vec3& d) {
    const Vec3 d0 = directions[v], p0 = positions[v];
    if (snapped[v] || !move(v, d)) return false;
    snapped[v] = 1, on_edge[v] = s;
    moved.push_back(v), moved_from.push_back(d0), moved_from_position.push_back(p0);
    return true;
  };
  // Crossed edge (nearer corner, farther corner or -1, sharp edge): onto the crease, the first that can.
  const auto cross = [&](const std::array<int, 3>& e) {
    const auto& [near, far, s] = e;
    touched.push_back(near);
    if (far >= 0) touched.push_back(far);
    if (!put_on_crease(near, s, closest_on_crease(near, s)) && far >= 0) (void)put_on_crease(far, s, closest_on_crease(far, s));
  };
  const SphereLocator grid_locator(triangles, directions);
  for (const std::vector<int>& crease : creases) {
    moved.clear(), touched.clear(), moved_from.clear(), moved_from_position.clear();
    for (int s : crease)
      for (int x : sharp[s]) {
        if (sharp_at[x].size() == 2) continue;
        Tri t = triangles[start_triangle(grid_locator, U[x])];
        std::sort(t.begin(), t.end(), [&](int a, int b) { return directions[a].dot(U[x]) > directions[b].dot(U[x]); });
        touched.insert(touched.end(), t.begin(), t.end());
        for (int w : t)
          if (put_on_crease(w, s, U[x])) break;
      }
    std::vector<std::array<int, 3>> crossed;
    for (int s : crease) crossings(grid_locator, s, crossed);
    r.crossings += static_cast<int>(crossed.size());
    std::sort(crossed.begin(), crossed.end(), [&](const auto& x, const auto& y) {
      return closest_on_crease(x[0], x[2]).dot(directions[x[0]]) > closest_on_crease(y[0], y[2]).dot(directions[y[0]]);
    });
    for (const auto& e : crossed)
      if (!snapped[e[0]] && (e[1] < 0 || !snapped[e[1]])) cross(e);

    // Gaps: where two vertices put on the crease are opposite corners of two grid triangles, the
    // edge between those triangles crosses it. Such an edge is opposite a crease vertex in one of its
    // faces; one of its corners goes on the crease too (the list grows as gaps close).
    for (size_t k = 0; k < moved.size(); ++k) {
      const int v = moved[k];
      for (int f : faces_at[v]) {
        const Tri& t = triangles[f];
        const int slot = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        const int p = t[(slot + 1) % 3], q = t[(slot + 2) % 3];
        for (int e : nearby(on_edge[v])) {
          const Vec3 &a = U[sharp[e][0]], &b = U[sharp[e][1]];
          if (orientation_on_sphere(a, b, directions[p]) * orientation_on_sphere(a, b, directions[q]) >= 0 ||
              orientation_on_sphere(directions[p], directions[q], a) * orientation_on_sphere(directions[p], directions[q], b) >= 0)
            continue;  // no proper crossing
          const Vec3 n = a.cross(b);
          int near = std::abs(directions[p].dot(n)) <= std::abs(directions[q].dot(n)) ? p : q, far = near == p ? q : p;
          if (snapped[near]) near = -1;
          if (snapped[far]) far = -1;
          if (near < 0) std::swap(near, far);
          if (near >= 0) cross({near, far, e});
        }
      }
    }
    if (moved.empty()) continue;

    // A crease is kept where its moves bring the faces they decide nearer the surface on average
    // without taking the worst beyond `tolerance` or where it was, or at least halve the mean and
    // raise that bound by half at most (a real crease with a short gap left); else it is undone: the
    // dihedral angles of a coarse but smooth surface (an animal's tessellation) are no crease to follow.
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    const auto [mean_with, worst_with] = deviation(touched);
    std::vector<Vec3> on_d, on_p;
    for (int v : moved) on_d.push_back(directions[v]), on_p.push_back(positions[v]);
    for (size_t k = moved.size(); k-- > 0;) directions[moved[k]] = moved_from[k], positions[moved[k]] = moved_from_position[k];
    const auto [mean_without, worst_without] = deviation(touched);
    const double bound = std::max(worst_without, tolerance);
    if ((mean_with <= mean_without && worst_with <= bound) || (mean_with <= 0.5 * mean_without && worst_with <= 1.5 * bound)) {
      for (size_t k = 0; k < moved.size(); ++k) directions[moved[k]] = on_d[k], positions[moved[k]] = on_p[k];
    } else {
      ++r.rejected_creases;
      for (int v : moved) snapped[v] = 0;
    }
  }
  r.snapped = static_cast<int>(std::count(snapped.begin(), snapped.end(), 1));
  r.creases = static_cast<int>(creases.size());
  if (report) *report = r;
  return snapped;
}

}  // namespace mm
