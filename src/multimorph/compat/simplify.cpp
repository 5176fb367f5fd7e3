#include "multimorph/compat/simplify.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <queue>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"

namespace mm {
namespace {

// A plane quadric: error(p) = p^T A p + 2 b.p + c (Garland & Heckbert 1997).
struct Quadric {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  double c = 0;
  void add_plane(const Vec3& n, double d) {  // n.p + d = 0, |n| = 1
    A += n * n.transpose();
    b += d * n;
    c += d * d;
  }
  Quadric& operator+=(const Quadric& q) {
    A += q.A, b += q.b, c += q.c;
    return *this;
  }
  [[nodiscard]] double operator()(const Vec3& p) const { return std::max(0.0, p.dot(A * p) + 2 * b.dot(p) + c); }
};

// A triangle whose doubled area is below this fraction of its shape's squared diagonal counts as
// zero-area (collinear corners up to rounding).
constexpr double kZeroArea = 1e-14;

// Below this error the quadric's value (p^T A p + 2 b.p + c, cancelling terms of size |p|²) is
// rounding noise: such collapses are candidates only, confirmed by explicit point-plane distances.
constexpr double kQuadricResolution = 1e-6;

class Collapser {
 public:
  Collapser(CompatibleSet& set, std::vector<Vec3>& dirs) : set_(set), dirs_(dirs) {
    const int nv = set.num_vertices(), ns = set.num_objects();
    faces_of_.resize(nv);
    for (int f = 0; f < static_cast<int>(set.triangles.size()); ++f)
      for (int v : set.triangles[f]) faces_of_[v].push_back(f);
    face_alive_.assign(set.triangles.size(), 1);
    vertex_alive_.assign(nv, 1);
    stamp_.assign(nv, 0);
    inv_diag2_.resize(ns);
    quadrics_.assign(static_cast<size_t>(ns) * nv, Quadric{});
    for (int s = 0; s < ns; ++s) {
      const BoundingBox box = bounding_box(set.mesh(s));
      inv_diag2_[s] = 1.0 / std::max(1e-300, box.diagonal() * box.diagonal());
      const auto& P = set.shapes[s];
      for (const Tri& t : set.triangles) {
        const Vec3 n = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
        if (n.norm() == 0) continue;
        const Vec3 u = n.normalized();
        for (int v : t) quadric(s, v).add_plane(u, -u.dot(P[t[0]]));
      }
    }
  }

  void run(const SimplifyOptions& options, SimplifyReport& report, std::vector<int>* kept) {
    keep_ = &options.keep;
    int alive = set_.num_vertices();
    report.vertices_before = alive;
    const bool explicit_check = options.max_error < kQuadricResolution;
    const double limit =
        explicit_check ? kQuadricResolution * kQuadricResolution : options.max_error * options.max_error;
    for (int f = 0; f < static_cast<int>(set_.triangles.size()); ++f)
      for (int k = 0; k < 3; ++k) push(set_.triangles[f][k], set_.triangles[f][(k + 1) % 3]);
    while (!heap_.empty() && alive > std::max(4, options.target_vertices)) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (!vertex_alive_[c.u] || !vertex_alive_[c.v] || stamp_[c.u] != c.stamp_u || stamp_[c.v] != c.stamp_v) continue;
      if (c.cost > limit) break;
      const double error = explicit_check ? plane_distance(c.u, c.v) : std::sqrt(c.cost);
      if (explicit_check && error > options.max_error) continue;
      if (!collapse(c.u, c.v)) continue;
      report.worst_error = std::max(report.worst_error, error);
      --alive;
    }
    compact(kept);
    report.vertices_after = set_.num_vertices();
  }

 private:
  struct Candidate {
    double cost;
    int u, v, stamp_u, stamp_v;
    bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
  };

  Quadric& quadric(int s, int v) { return quadrics_[static_cast<size_t>(s) * set_.num_vertices() + v]; }

  double cost(int u, int v) {
    double e = 0;
    for (int s = 0; s < set_.num_objects(); ++s) {
      Quadric q = quadric(s, u);
      q += quadric(s, v);
      const Vec3& pv = set_.shapes[s][v];
      e += inv_diag2_[s] * q(pv);
    }
    return e;
  }

  // The largest distance, over the shapes and relative to each one's diagonal, from v to the plane
  // of a face around u that the collapse keeps: zero when the collapse changes no shape.
  double plane_distance(int u, int v) const {
    double worst = 0;
    for (int f : faces_of_[u]) {
      if (!face_alive_[f]) continue;
      const Tri& t = set_.triangles[f];
      if (std::find(t.begin(), t.end(), v) != t.end()) continue;
      for (int s = 0; s < set_.num_objects(); ++s) {
        const auto& P = set_.shapes[s];
        const Vec3 n = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
        const double len = n.norm();
        if (len == 0) continue;  // zero-area: guarded in collapse()
        worst = std::max(worst, std::abs(n.dot(P[v] - P[u])) / len * std::sqrt(inv_diag2_[s]));
      }
    }
    return worst;
  }

  void push(int u, int v) { heap_.push({cost(u, v), u, v, stamp_[u], stamp_[v]}); }

  void neighbours(int v, std::vector<int>& out) const {
    out.clear();
    for (int f : faces_of_[v])
      if (face_alive_[f])
        for (int w : set_.triangles[f])
          if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  // Half-edge collapse u -> v (u disappears), if it keeps the map and every shape valid.
  bool collapse(int u, int v) {
    if (!keep_->empty() && (*keep_)[u]) return false;
    neighbours(u, nu_);
    neighbours(v, nv_);
    common_.clear();
    std::set_intersection(nu_.begin(), nu_.end(), nv_.begin(), nv_.end(), std::back_inserter(common_));
    if (common_.size() != 2) return false;  // link condition (closed manifold: exactly two opposite vertices)
    for (int f : faces_of_[u]) {
      if (!face_alive_[f]) continue;
      Tri t = set_.triangles[f];
      if (std::find(t.begin(), t.end(), v) != t.end()) continue;  // removed by the collapse
      const Tri old = t;
      std::replace(t.begin(), t.end(), u, v);
      // Never worse on the sphere: no flip, and no new zero-area triangle (old zero-area ones,
      // from degenerate overlays, may stay until they are collapsed away).
      const int before = orientation_on_sphere(dirs_[old[0]], dirs_[old[1]], dirs_[old[2]]);
      const int after = orientation_on_sphere(dirs_[t[0]], dirs_[t[1]], dirs_[t[2]]);
      if (after < 0 || (after == 0 && before > 0)) return false;
      // In every shape: no flip, no new zero-area triangle, and a zero-area one stays zero-area
      // (it has no plane in the quadrics, so growing it would change the shape unmeasured).
      for (int s = 0; s < set_.num_objects(); ++s) {
        const auto& P = set_.shapes[s];
        const Vec3 n0 = (P[old[1]] - P[old[0]]).cross(P[old[2]] - P[old[0]]);
        const Vec3 n1 = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
        const double zero = kZeroArea / inv_diag2_[s];
        const bool flat0 = n0.norm() <= zero, flat1 = n1.norm() <= zero;
        if (flat0 ? !flat1 : (flat1 || !(n1.dot(n0) > 0))) return false;
      }
    }
    for (int f : faces_of_[u]) {
      if (!face_alive_[f]) continue;
      Tri& t = set_.triangles[f];
      if (std::find(t.begin(), t.end(), v) != t.end()) {
        face_alive_[f] = 0;
        continue;
      }
      std::replace(t.begin(), t.end(), u, v);
      faces_of_[v].push_back(f);
    }
    vertex_alive_[u] = 0;
    for (int s = 0; s < set_.num_objects(); ++s) quadric(s, v) += quadric(s, u);
    ++stamp_[v];  // v's quadric changed: its candidates are re-made; the others' stay valid
    std::erase_if(faces_of_[v], [&](int f) { return !face_alive_[f]; });
    neighbours(v, nv_);
    for (int w : nv_) {
      push(v, w);
      push(w, v);
    }
    return true;
  }

  void compact(std::vector<int>* kept) {
    std::vector<int> index(set_.num_vertices(), -1);
    int n = 0;
    if (kept) kept->clear();
    for (int v = 0; v < set_.num_vertices(); ++v)
      if (vertex_alive_[v]) {
        index[v] = n++;
        if (kept) kept->push_back(v);
      }
    std::vector<Tri> tris;
    for (size_t f = 0; f < set_.triangles.size(); ++f)
      if (face_alive_[f])
        tris.push_back({index[set_.triangles[f][0]], index[set_.triangles[f][1]], index[set_.triangles[f][2]]});
    auto keep = [&](std::vector<Vec3>& values) {
      std::vector<Vec3> out(n);
      for (size_t v = 0; v < values.size(); ++v)
        if (index[v] >= 0) out[index[v]] = values[v];
      values = std::move(out);
    };
    for (auto& shape : set_.shapes) keep(shape);
    keep(dirs_);
    set_.triangles = std::move(tris);
  }

  CompatibleSet& set_;
  std::vector<Vec3>& dirs_;
  std::vector<std::vector<int>> faces_of_;
  std::vector<char> face_alive_, vertex_alive_;
  std::vector<int> stamp_;
  std::vector<double> inv_diag2_;
  std::vector<Quadric> quadrics_;
  std::priority_queue<Candidate> heap_;
  std::vector<int> nu_, nv_, common_;
  const std::vector<char>* keep_ = nullptr;
};

}  // namespace

void simplify_compatible(CompatibleSet& set, std::vector<Vec3>& directions, const SimplifyOptions& options,
                         SimplifyReport* report, std::vector<int>* kept) {
  if (static_cast<int>(directions.size()) != set.num_vertices())
    throw InvalidInput("simplify: one sphere direction per vertex is needed");
  if (!options.keep.empty() && static_cast<int>(options.keep.size()) != set.num_vertices())
    throw InvalidInput("simplify: the vertices to keep need one flag per vertex");
  SimplifyReport r;
  Collapser(set, directions).run(options, r, kept);
  if (report) *report = r;
}

}  // namespace mm
