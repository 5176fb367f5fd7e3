#include "multimorph/compat/creases.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/compat/detail/vertices_under.h"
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

// A grid edge that a sharp edge crosses: its corners not yet on a crease, nearer first (far may be
// -1), and the sharp edge.
struct Crossing {
  int near, far, sharp;
};

// The state of one input's crease following: its sharp edges and creases, the grid's directions and
// surface points as moved so far, and the moves of the crease being followed.
class CreaseSnapper {
 public:
  CreaseSnapper(const MappedSurface& surface, const SphereLocator& locator, const std::vector<Tri>& triangles,
                double crease_angle_deg, std::vector<Vec3>& directions, std::vector<Vec3>& positions,
                const std::vector<char>& pinned)
      : input_(*surface.mesh),
        U_(*surface.directions),
        locator_(locator),
        triangles_(triangles),
        directions_(directions),
        positions_(positions),
        grid_(build_topology(TriMesh{directions, triangles})),
        faces_at_(detail::faces_at_vertices(triangles, static_cast<int>(directions.size()))),
        under_(*surface.mesh, *surface.directions, triangles, directions),
        snapped_(directions.size(), 0),
        on_edge_(directions.size(), -1),
        pinned_(pinned) {
    find_creases(crease_angle_deg);
  }

  [[nodiscard]] const std::vector<std::vector<int>>& creases() const { return creases_; }
  [[nodiscard]] int sharp_edges() const { return static_cast<int>(sharp_.size()); }
  [[nodiscard]] const std::vector<char>& snapped() const { return snapped_; }

  // Puts grid vertices on crease c: its corners and ends (input vertices with other than two sharp
  // edges) take the nearest corner of their grid triangle that can move there (a cube's corner stays
  // a corner); every grid edge it crosses gets a corner on it, the nearer one where it can move,
  // else the farther. Two consecutive crossings lie on one grid triangle, so the vertices put on the
  // crease are joined by grid edges along it. Then the gaps are closed. Returns the crossings.
  int follow(const SphereLocator& grid_locator, const std::vector<int>& crease) {
    moved_.clear(), touched_.clear(), moved_from_.clear(), moved_from_position_.clear();
    for (int s : crease)
      for (int x : sharp_[s]) {
        if (sharp_at_[x].size() == 2) continue;
        Tri t = triangles_[start_triangle(grid_locator, U_[x])];
        std::sort(t.begin(), t.end(),
                  [&](int a, int b) { return directions_[a].dot(U_[x]) > directions_[b].dot(U_[x]); });
        touched_.insert(touched_.end(), t.begin(), t.end());
        for (int w : t)
          if (put_on_crease(w, s, U_[x])) break;
      }
    std::vector<Crossing> crossed;
    for (int s : crease) crossings(grid_locator, s, crossed);
    std::sort(crossed.begin(), crossed.end(), [&](const Crossing& x, const Crossing& y) {
      return closest_on_crease(x.near, x.sharp).dot(directions_[x.near]) >
             closest_on_crease(y.near, y.sharp).dot(directions_[y.near]);
    });
    for (const Crossing& e : crossed)
      if (!snapped_[e.near] && (e.far < 0 || !snapped_[e.far])) cross(e);
    close_gaps();
    return static_cast<int>(crossed.size());
  }

  // Keeps the last crease followed where its moves bring the faces they decide nearer the surface on
  // average without taking the worst beyond `tolerance` or where it was, or at least halve the mean
  // and raise that bound by half at most (a real crease with a short gap left); else undoes it: the
  // dihedral angles of a coarse but smooth surface (an animal's tessellation) are no crease to
  // follow. The mean is taken at the faces' sample points (ring_deviation), the worst also at the
  // input's vertices under the faces the moves changed: a tip narrower than a face, which the
  // samples miss and a crease followed next to it would cut (the armadillo's head: 0.57 % instead of
  // 0.35 %). Returns whether it was kept.
  bool keep_or_undo(double tolerance) {
    if (moved_.empty()) return true;
    std::sort(touched_.begin(), touched_.end());
    touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
    std::vector<int> changed;
    for (int v : moved_) changed.insert(changed.end(), faces_at_[v].begin(), faces_at_[v].end());
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    std::vector<std::pair<int, int>> sorted;
    const auto [mean_with, sampled_with] = deviation(touched_);
    const double worst_with = std::max(sampled_with, under_.deviation(changed, directions_, positions_, &sorted));
    std::vector<Vec3> on_d, on_p;
    for (int v : moved_) on_d.push_back(directions_[v]), on_p.push_back(positions_[v]);
    for (size_t k = moved_.size(); k-- > 0;)
      directions_[moved_[k]] = moved_from_[k], positions_[moved_[k]] = moved_from_position_[k];
    const auto [mean_without, sampled_without] = deviation(touched_);
    const double bound = std::max({sampled_without, under_.deviation(changed, directions_, positions_), tolerance});
    if ((mean_with <= mean_without && worst_with <= bound) ||
        (mean_with <= 0.5 * mean_without && worst_with <= 1.5 * bound)) {
      for (size_t k = 0; k < moved_.size(); ++k) directions_[moved_[k]] = on_d[k], positions_[moved_[k]] = on_p[k];
      under_.resort(changed, sorted);
      return true;
    }
    for (int v : moved_) snapped_[v] = 0;
    return false;
  }

 private:
  // The sharp edges (faces' normals more than the crease angle apart), the sharp edges at each input
  // vertex, and the creases: connected sets of sharp edges (a cube's twelve edges are one).
  void find_creases(double crease_angle_deg) {
    const MeshTopology topo = build_topology(input_);
    const std::vector<Vec3> normals = face_normals(input_);
    const double cos_crease = std::cos(crease_angle_deg * std::numbers::pi / 180.0);
    sharp_at_.resize(input_.num_vertices());
    for (const Edge& e : topo.edges) {
      const int h = e.halfedge, t = topo.twin[h];
      if (t < 0 || normals[h / 3].dot(normals[t / 3]) >= cos_crease) continue;
      sharp_at_[e.v0].push_back(static_cast<int>(sharp_.size()));
      sharp_at_[e.v1].push_back(static_cast<int>(sharp_.size()));
      sharp_.push_back({e.v0, e.v1});
    }
    DisjointSets chains(static_cast<int>(sharp_.size()));
    for (const std::vector<int>& at : sharp_at_)
      for (size_t k = 1; k < at.size(); ++k) chains.unite(at[k], at[0]);
    std::vector<int> crease_of(sharp_.size(), -1);
    for (int s = 0; s < static_cast<int>(sharp_.size()); ++s) {
      int& c = crease_of[chains.find(s)];
      if (c < 0) c = static_cast<int>(creases_.size()), creases_.emplace_back();
      creases_[c].push_back(s);
    }
  }

  // The point of the crease closest to grid vertex w: on sharp edge s or a sharp edge next to it.
  [[nodiscard]] Vec3 closest_on_crease(int w, int s) const {
    Vec3 best = U_[sharp_[s][0]];
    for (int end : sharp_[s])
      for (int e : sharp_at_[end])
        if (const Vec3 c = closest_on_arc(U_[sharp_[e][0]], U_[sharp_[e][1]], directions_[w]);
            c.dot(directions_[w]) > best.dot(directions_[w]))
          best = c;
    return best;
  }

  // The sharp edges within three steps of sharp edge s along the creases.
  [[nodiscard]] std::vector<int> nearby(int s) const {
    std::vector<int> out = {s};
    for (size_t begin = 0, step = 0; step < 3; ++step) {
      const size_t end = out.size();
      for (size_t k = begin; k < end; ++k)
        for (int x : sharp_[out[k]])
          for (int e : sharp_at_[x])
            if (std::find(out.begin(), out.end(), e) == out.end()) out.push_back(e);
      begin = end;
    }
    return out;
  }

  // Moves grid vertex v to direction d (and its surface point) unless a grid triangle at v would
  // flip or a remesh face degenerate (three corners on one straight crease), or v is pinned.
  bool move(int v, const Vec3& d) {
    if (!pinned_.empty() && pinned_[v]) return false;
    const Vec3 d0 = directions_[v], p0 = positions_[v];
    directions_[v] = d;
    positions_[v] = detail::surface_point(input_, locator_, d);
    if (detail::ring_positive(triangles_, faces_at_[v], directions_) &&
        detail::ring_nondegenerate(triangles_, faces_at_[v], positions_))
      return true;
    directions_[v] = d0, positions_[v] = p0;
    return false;
  }

  bool put_on_crease(int v, int s, const Vec3& d) {
    const Vec3 d0 = directions_[v], p0 = positions_[v];
    if (snapped_[v] || !move(v, d)) return false;
    snapped_[v] = 1, on_edge_[v] = s;
    moved_.push_back(v), moved_from_.push_back(d0), moved_from_position_.push_back(p0);
    return true;
  }

  // A crossed edge's corners onto the crease: the first that can move.
  void cross(const Crossing& e) {
    touched_.push_back(e.near);
    if (e.far >= 0) touched_.push_back(e.far);
    if (!put_on_crease(e.near, e.sharp, closest_on_crease(e.near, e.sharp)) && e.far >= 0)
      (void)put_on_crease(e.far, e.sharp, closest_on_crease(e.far, e.sharp));
  }

  // The mean and the largest ring_deviation of some vertices.
  [[nodiscard]] std::pair<double, double> deviation(const std::vector<int>& vertices) const {
    double sum = 0, worst = 0;
    for (int v : vertices) {
      const double d = detail::ring_deviation(input_, locator_, triangles_, faces_at_[v], v, directions_, positions_);
      sum += d, worst = std::max(worst, d);
    }
    return {vertices.empty() ? 0.0 : sum / static_cast<double>(vertices.size()), worst};
  }

  // The grid triangle that contains direction d as the grid is now: the located one (on the grid as
  // it was) or one around its corners (a move is shorter than a grid edge).
  [[nodiscard]] int start_triangle(const SphereLocator& grid_locator, const Vec3& d) const {
    const auto contains = [&](int f) {
      const Tri& t = triangles_[f];
      for (int k = 0; k < 3; ++k)
        if (orientation_on_sphere(directions_[t[k]], directions_[t[(k + 1) % 3]], d) < 0) return false;
      return true;
    };
    const int located = grid_locator.locate(d).face;
    if (contains(located)) return located;
    for (int x : triangles_[located])
      for (int f : faces_at_[x])
        if (contains(f)) return f;
    return located;
  }

  // Walks sharp edge s's arc through the grid as it is now: the grid edges it crosses that have no
  // corner on its arc yet.
  void crossings(const SphereLocator& grid_locator, int s, std::vector<Crossing>& out) const {
    const Vec3 &a = U_[sharp_[s][0]], &b = U_[sharp_[s][1]];
    const Vec3 n = a.cross(b).normalized();
    const auto on_arc = [&](int v) { return snapped_[v] && std::abs(directions_[v].dot(n)) < 1e-9; };
    int f = start_triangle(grid_locator, a), entry = -1;
    for (size_t step = 0; step < triangles_.size(); ++step) {
      const Tri& t = triangles_[f];
      int exit = -1;
      for (int k = 0; k < 3 && exit < 0; ++k) {
        const int p = t[k], q = t[(k + 1) % 3];
        if (3 * f + k == entry || orientation_on_sphere(directions_[p], directions_[q], b) >= 0) continue;
        if (orientation_on_sphere(a, b, directions_[p]) * orientation_on_sphere(a, b, directions_[q]) <= 0) exit = k;
      }
      if (exit < 0) return;  // b is in this triangle (or a degenerate touch: nothing more to cross)
      int p = t[exit], q = t[(exit + 1) % 3];
      if (!on_arc(p) && !on_arc(q)) {
        if (std::abs(directions_[p].dot(n)) > std::abs(directions_[q].dot(n))) std::swap(p, q);
        if (snapped_[p]) p = -1;
        if (snapped_[q]) q = -1;
        if (p < 0) std::swap(p, q);
        if (p >= 0) out.push_back({p, q, s});
      }
      entry = grid_.twin[3 * f + exit];
      if (entry < 0) return;
      f = entry / 3;
    }
  }

  // Gaps: where two vertices put on the crease are opposite corners of two grid triangles, the edge
  // between those triangles crosses it. Such an edge is opposite a crease vertex in one of its
  // faces; one of its corners goes on the crease too (the list grows as gaps close).
  void close_gaps() {
    for (size_t k = 0; k < moved_.size(); ++k) {
      const int v = moved_[k];
      for (int f : faces_at_[v]) {
        const Tri& t = triangles_[f];
        const int slot = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        const int p = t[(slot + 1) % 3], q = t[(slot + 2) % 3];
        for (int e : nearby(on_edge_[v])) {
          const Vec3 &a = U_[sharp_[e][0]], &b = U_[sharp_[e][1]];
          if (orientation_on_sphere(a, b, directions_[p]) * orientation_on_sphere(a, b, directions_[q]) >= 0 ||
              orientation_on_sphere(directions_[p], directions_[q], a) *
                      orientation_on_sphere(directions_[p], directions_[q], b) >=
                  0)
            continue;  // no proper crossing
          const Vec3 n = a.cross(b);
          int near = std::abs(directions_[p].dot(n)) <= std::abs(directions_[q].dot(n)) ? p : q,
              far = near == p ? q : p;
          if (snapped_[near]) near = -1;
          if (snapped_[far]) far = -1;
          if (near < 0) std::swap(near, far);
          if (near >= 0) cross({near, far, e});
        }
      }
    }
  }

  const TriMesh& input_;
  const std::vector<Vec3>& U_;  // the input's map
  const SphereLocator& locator_;
  const std::vector<Tri>& triangles_;
  std::vector<Vec3>& directions_;
  std::vector<Vec3>& positions_;
  const MeshTopology grid_;
  const std::vector<std::vector<int>> faces_at_;
  detail::VerticesUnder under_;  // kept in step with the creases kept
  std::vector<std::array<int, 2>> sharp_;
  std::vector<std::vector<int>> sharp_at_;
  std::vector<std::vector<int>> creases_;  // sharp edges per crease
  std::vector<char> snapped_;
  std::vector<int> on_edge_;  // the sharp edge a vertex was put on
  const std::vector<char>& pinned_;
  // The crease being followed: its moves, where the moved vertices were, and whose faces they decide.
  std::vector<int> moved_, touched_;
  std::vector<Vec3> moved_from_, moved_from_position_;
};

}  // namespace

std::vector<char> snap_to_creases(const MappedSurface& surface, const SphereLocator& locator,
                                  const std::vector<Tri>& triangles, double crease_angle_deg, double tolerance,
                                  std::vector<Vec3>& directions, std::vector<Vec3>& positions, CreaseSnapReport* report,
                                  const std::vector<char>& pinned) {
  CreaseSnapper snapper(surface, locator, triangles, crease_angle_deg, directions, positions, pinned);
  CreaseSnapReport r;
  r.sharp_edges = snapper.sharp_edges();
  r.creases = static_cast<int>(snapper.creases().size());
  if (!snapper.creases().empty()) {
    const SphereLocator grid_locator(triangles, directions);
    for (const std::vector<int>& crease : snapper.creases()) {
      r.crossings += snapper.follow(grid_locator, crease);
      r.rejected_creases += !snapper.keep_or_undo(tolerance);
    }
  }
  r.snapped = static_cast<int>(std::count(snapper.snapped().begin(), snapper.snapped().end(), 1));
  if (report) *report = r;
  return snapper.snapped();
}

}  // namespace mm
