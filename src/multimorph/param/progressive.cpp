// Coarse-to-fine spherical embedding (after Praun & Hoppe 2003, "Spherical parametrization and
// remeshing"): simplify by half-edge collapses to a tetrahedron, embed it, then undo the collapses
// one by one. Undoing u -> v puts u next to v inside the sector that u's faces occupy at v; for a
// small enough offset every face of u is positive (the sector is < 2π), and each position is
// checked with the exact orientation predicate. Between splits a distortion energy is lowered by
// flip-free moves. So every intermediate map is bijective, and the final one is too.
//
// Energies of a face with reference area A (the surface area it stands for), Dirichlet energy
// W = A‖J‖² = ½ Σ cot θ_k |e_k|² (J: surface triangle -> chord triangle) and map area
// a = det[x_i, x_j, x_k] / 2 (so det J = a / A, and a -> 0 at a flip):
//   AreaAndAngle:       A (α (σ1/σ2 + σ2/σ1) + 1/det J)         = (α A W + A²) / a
//                       (MIPS plus an area term, as AMIPS, Fu, Liu & Guo 2015; its det J term
//                       sums to a constant on the sphere and is left out: on a coarse mesh,
//                       where Σ a is not quite constant, it would pull the polyhedron flat)
//   SymmetricDirichlet: A (α ‖J‖² + ‖J⁻¹‖²)                     = W (α + A² / a²)
// Both grow without bound as a -> 0 (down to det J = 1e-12, below which they continue finite):
// barriers that keep every move away from a flip; the exact predicate has the last word.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/param/detail/stages.h"
#include "multimorph/param/laplacian.h"

namespace mm::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxDegree = 12;        // quality phase of the simplification
constexpr double kMinQuality = 1e-3;  // input triangles are fattened up to this shape quality
constexpr double kCoarseMinQuality = 0.3;  // faces made by collapses, to this
constexpr double kSliver = 0.015;     // strict simplification: no new face with 2√3|n|/Σl² (quality) < 0.05
constexpr double kGrowth = 1.5;       // optimize whenever the vertex count has grown by this factor
constexpr int kLevelSweeps = 10;      // at most, per level (3x below 2000 vertices)
constexpr double kGlobalLevels = 0.25;  // global steps (a factorization) at levels up to this share of #V
constexpr double kMoved = 1e-8;       // a move below this (squared, relative to the ring) counts as still
constexpr double kDetFloor = 1e-12;   // the energy treats det J below this as this
constexpr double kLevelTolerance = 3e-3;     // of the excess energy
constexpr double kLevelRelTolerance = 3e-4;  // of the energy
constexpr double kFinalRelShare = 1.0 / 30;  // final: of the energy, times the tolerance

bool contains(const Tri& t, int x) { return t[0] == x || t[1] == x || t[2] == x; }
int slot_of(const Tri& t, int x) { return t[0] == x ? 0 : (t[1] == x ? 1 : 2); }

Vec3 face_normal(const std::vector<Vec3>& p, const Tri& t) { return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]); }

//! Unit tangent basis (t1, t2) at unit vector x with t1 x t2 = x.
void tangent_basis(const Vec3& x, Vec3& t1, Vec3& t2) {
  const Vec3 a = std::abs(x.x()) < 0.6 ? Vec3::UnitX() : (std::abs(x.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  t1 = a.cross(x).normalized();
  t2 = x.cross(t1);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- simplification ---------------------------------------------------------------------------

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
        const double l2 = (P[t[1]] - P[t[0]]).squaredNorm() + (P[t[2]] - P[t[1]]).squaredNorm() +
                          (P[t[0]] - P[t[2]]).squaredNorm();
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

namespace {

// ---- the distortion energy on a changing mesh -----------------------------------------------------

class Stretch {
 public:
  Stretch(const TriMesh& mesh, const StretchOptions& o)
      : P_(mesh.positions),
        original_(&mesh.triangles),
        alpha_(o.angle_weight),
        area_kind_(o.kind == StretchKind::AreaAndAngle) {}

  std::vector<Tri> tris;
  std::vector<std::vector<int>> vf;          // alive faces of each vertex
  std::vector<Vec3> X;                       // the map
  std::vector<double> mass, S;               // per vertex: area mass; Σ regularized area of its faces
  std::vector<double> area;                  // per face: regularized surface area of its triangle
  std::vector<std::array<double, 3>> cot;    // per face: cotangent at each slot (regularized)
  std::vector<double> rep;                   // per face: the surface area it stands for
  double scale = 1.0;                        // reference areas times this sum to the map's

  void init_storage(int nv, int nf) {
    vf.assign(nv, {});
    X.assign(nv, Vec3::UnitZ());
    mass.assign(nv, 0.0);
    S.assign(nv, 0.0);
    area.assign(nf, 0.0);
    cot.assign(nf, {0, 0, 0});
    rep.assign(nf, 0.0);
  }

  //! Regularized area and cotangents of face f's current triangle in 3D.
  void face_geometry(int f) {
    const Tri& t = tris[f];
    const Vec3 &a = P_[t[0]], &b = P_[t[1]], &c = P_[t[2]];
    const double l0 = (b - c).squaredNorm(), l1 = (c - a).squaredNorm(), l2 = (a - b).squaredNorm();
    // Shape quality 4√3 A / Σ l² is 1 for an equilateral triangle; slivers are fattened to
    // kMinQuality (the cotangents shrink by the same factor: still a positive semi-definite form).
    // Faces made by collapses stand for a patch of surface, not for their own shape: rounder.
    const double q = (original_ && t == (*original_)[f]) ? kMinQuality : kCoarseMinQuality;
    const double A = std::max(0.5 * (b - a).cross(c - a).norm(), q * (l0 + l1 + l2) / (4 * std::sqrt(3.0)));
    area[f] = A;
    if (!(A > 0)) {
      cot[f] = {0, 0, 0};
      return;
    }
    cot[f] = {(l1 + l2 - l0) / (4 * A), (l2 + l0 - l1) / (4 * A), (l0 + l1 - l2) / (4 * A)};
  }

  void vertex_sum(int x) {
    double s = 0;
    for (int f : vf[x]) s += area[f];
    S[x] = s;
  }

  //! Each vertex's mass, spread over its faces by area.
  void face_rep(int f) {
    double r = 0;
    for (int x : tris[f])
      if (S[x] > 0) r += mass[x] * area[f] / S[x];
    rep[f] = r;
  }

  struct Kernel {
    double e, e_w, e_a, e_wa, e_aa;  // energy and partials in (w, a); e_ww = 0 for both kinds
  };

  Kernel kernel(double w, double a, double k) const {
    if (!(k > 0)) return {0, 0, 0, 0, 0};  // a face that stands for no surface
    // Below det J = kDetFloor (or where a rounds to <= 0 while the exact predicate says positive)
    // the barrier continues as its second-order Taylor polynomial: finite, so one such face
    // neither freezes its vertices nor stops the optimization, and still decreasing in a, so
    // moves that open it are accepted. Flips are ruled out by the exact checks, not here.
    const double floor = kDetFloor * k;
    if (a < floor) {
      const Kernel q = barrier(w, floor, k);
      const double d = a - floor;
      return {q.e + q.e_a * d + 0.5 * q.e_aa * d * d, q.e_w, q.e_a + q.e_aa * d, q.e_wa, q.e_aa};
    }
    return barrier(w, a, k);
  }

  Kernel barrier(double w, double a, double k) const {
    const double ia = 1.0 / a;
    if (area_kind_) {
      const double p = alpha_ * k * w + k * k;
      return {p * ia, alpha_ * k * ia, -p * ia * ia, -alpha_ * k * ia * ia, 2 * p * ia * ia * ia};
    }
    const double kk = k * k;
    return {w * (alpha_ + kk * ia * ia), alpha_ + kk * ia * ia, -2 * w * kk * ia * ia * ia, -2 * kk * ia * ia * ia,
            6 * w * kk * ia * ia * ia * ia};
  }

  //! Energy of face f with the vertex at slot s moved to xi (finite: positivity is checked exactly
  //! by the callers).
  double face_energy(int f, int s, const Vec3& xi) const {
    const Tri& t = tris[f];
    const Vec3& xj = X[t[(s + 1) % 3]];
    const Vec3& xk = X[t[(s + 2) % 3]];
    const double a = 0.5 * xi.dot(xj.cross(xk));
    const auto& c = cot[f];
    const double w = 0.5 * (c[(s + 2) % 3] * (xi - xj).squaredNorm() + c[s] * (xj - xk).squaredNorm() +
                            c[(s + 1) % 3] * (xk - xi).squaredNorm());
    return kernel(w, a, scale * rep[f]).e;
  }

  double face_energy(int f) const { return face_energy(f, 0, X[tris[f][0]]); }

  double vertex_energy(int i, const Vec3& xi) const {
    double e = 0;
    for (int f : vf[i]) e += face_energy(f, slot_of(tris[f], i), xi);
    return e;
  }

  bool positive_at(int i, const Vec3& xi) const {
    for (int f : vf[i]) {
      const Tri& t = tris[f];
      const int s = slot_of(t, i);
      if (orientation_on_sphere(xi, X[t[(s + 1) % 3]], X[t[(s + 2) % 3]]) <= 0) return false;
    }
    return true;
  }

  //! Energy and gradient (3D) of the faces of vertex i and, with T (a tangent basis at x_i), the
  //! Hessian in that basis (2x2); `reach` = the largest squared edge at i.
  void derivatives(int i, double& e, Vec3& g, const Eigen::Matrix<double, 3, 2>* T, Eigen::Matrix2d* H,
                   double& reach) const {
    const Vec3& xi = X[i];
    e = 0;
    reach = 0;
    g.setZero();
    if (H) H->setZero();
    for (int f : vf[i]) {
      const Tri& t = tris[f];
      const int s = slot_of(t, i);
      const Vec3& xj = X[t[(s + 1) % 3]];
      const Vec3& xk = X[t[(s + 2) % 3]];
      const Vec3 dj = xi - xj, dk = xi - xk;
      reach = std::max(reach, dj.squaredNorm());
      const Vec3 ga = 0.5 * xj.cross(xk);
      const double a = xi.dot(ga);
      const auto& c = cot[f];
      const double ci = c[s], cj = c[(s + 1) % 3], ck = c[(s + 2) % 3];
      const double w = 0.5 * (ck * dj.squaredNorm() + ci * (xj - xk).squaredNorm() + cj * dk.squaredNorm());
      const Vec3 gw = ck * dj + cj * dk;
      const Kernel q = kernel(w, a, scale * rep[f]);
      e += q.e;
      g += q.e_w * gw + q.e_a * ga;
      if (H) {
        const Eigen::Vector2d w2 = T->transpose() * gw, a2 = T->transpose() * ga;
        const double d = q.e_w * (cj + ck);
        (*H)(0, 0) += d + 2 * q.e_wa * w2.x() * a2.x() + q.e_aa * a2.x() * a2.x();
        (*H)(1, 1) += d + 2 * q.e_wa * w2.y() * a2.y() + q.e_aa * a2.y() * a2.y();
        (*H)(0, 1) += q.e_wa * (w2.x() * a2.y() + w2.y() * a2.x()) + q.e_aa * a2.x() * a2.y();
      }
    }
    if (H) (*H)(1, 0) = (*H)(0, 1);
  }

  //! One projected-Newton step of vertex i on the sphere, flip-free backtracking line search.
  //! Returns whether it moved by more than a negligible amount.
  bool newton(int i) {
    const Vec3 xi = X[i];
    Vec3 t1, t2;
    tangent_basis(xi, t1, t2);
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = t2;
    double e0, reach;
    Vec3 g;
    Eigen::Matrix2d H;
    derivatives(i, e0, g, &T, &H, reach);
    if (!std::isfinite(e0)) return false;
    const Eigen::Vector2d g2 = T.transpose() * g;
    if (!(g2.squaredNorm() > 0)) return false;
    // Tangent Hessian with the retraction's curvature term, made positive definite.
    const Eigen::Matrix2d H2 = H - xi.dot(g) * Eigen::Matrix2d::Identity();
    const double m = 0.5 * (H2(0, 0) + H2(1, 1));
    const double r = std::hypot(0.5 * (H2(0, 0) - H2(1, 1)), H2(0, 1));
    const double floor = 1e-8 * (std::abs(m) + r) + 1e-300;
    const double l1 = std::max(std::abs(m + r), floor), l2 = std::max(std::abs(m - r), floor);
    Eigen::Vector2d v1 = r > 0 ? Eigen::Vector2d(m + r - H2(1, 1), H2(0, 1)) : Eigen::Vector2d(1, 0);
    if (!(v1.squaredNorm() > 1e-30 * (m * m + r * r))) v1 = Eigen::Vector2d(H2(0, 1), m + r - H2(0, 0));
    v1 = v1.squaredNorm() > 0 ? v1.normalized() : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d v2(-v1.y(), v1.x());
    Eigen::Vector2d d = -(v1.dot(g2) / l1) * v1 - (v2.dot(g2) / l2) * v2;
    const double cap = 0.5 * std::sqrt(reach);
    if (d.norm() > cap) d *= cap / d.norm();
    const double slope = g2.dot(d);
    if (!(slope < 0)) return false;
    const Vec3 step = T * d;
    double t = 1.0;
    for (int tries = 0; tries < 20; ++tries, t *= 0.5) {
      const Vec3 x = (xi + t * step).normalized();
      if (x == xi) return false;
      if (!(vertex_energy(i, x) <= e0 + 1e-4 * t * slope) || !positive_at(i, x)) continue;
      X[i] = x;
      return (x - xi).squaredNorm() > kMoved * reach;
    }
    return false;
  }

  //! Refresh the reference data of the alive part, and the scale.
  void recompute(const std::vector<int>& verts, const std::vector<int>& faces) {
    tbb::parallel_for(size_t{0}, faces.size(), [&](size_t i) { face_geometry(faces[i]); });
    tbb::parallel_for(size_t{0}, verts.size(), [&](size_t i) { vertex_sum(verts[i]); });
    tbb::parallel_for(size_t{0}, faces.size(), [&](size_t i) { face_rep(faces[i]); });
    double map_area = 0, ref_area = 0;
    for (int f : faces) {
      const Tri& t = tris[f];
      map_area += 0.5 * X[t[0]].dot(X[t[1]].cross(X[t[2]]));
      ref_area += rep[f];
    }
    scale = ref_area > 0 ? map_area / ref_area : 1.0;
  }

  double total_energy(const std::vector<int>& faces) const {
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, faces.size(), 4096), 0.0,
        [&](const tbb::blocked_range<size_t>& r, double e) {
          for (size_t i = r.begin(); i < r.end(); ++i) e += face_energy(faces[i]);
          return e;
        },
        std::plus<>());
  }

  //! Lower bound of the energy over all maps with the same reference areas.
  double energy_bound(const std::vector<int>& faces) const {
    double a = 0;
    for (int f : faces) a += scale * rep[f];
    return (area_kind_ ? 2 * alpha_ + 1 : 4 * std::sqrt(alpha_)) * a;
  }

  bool all_positive(const std::vector<int>& faces) const {
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, faces.size(), 4096), true,
        [&](const tbb::blocked_range<size_t>& r, bool ok) {
          for (size_t i = r.begin(); i < r.end() && ok; ++i) {
            const Tri& t = tris[faces[i]];
            ok = orientation_on_sphere(X[t[0]], X[t[1]], X[t[2]]) > 0;
          }
          return ok;
        },
        [](bool a, bool b) { return a && b; });
  }

  //! Greedy colouring of the alive vertices: no two of one colour share a face.
  std::vector<std::vector<int>> colour(const std::vector<int>& verts) const {
    std::vector<int> col(vf.size(), -1);
    std::vector<std::vector<int>> classes;
    std::vector<int> used;
    for (int i : verts) {
      used.clear();
      for (int f : vf[i])
        for (int x : tris[f])
          if (x != i && col[x] >= 0) used.push_back(col[x]);
      std::sort(used.begin(), used.end());
      int c = 0;
      for (int u : used) {
        if (u == c) ++c;
        else if (u > c) break;
      }
      col[i] = c;
      if (c >= static_cast<int>(classes.size())) classes.resize(c + 1);
      classes[c].push_back(i);
    }
    return classes;
  }

  //! Gauss-Seidel sweep over the active vertices, colour by colour in parallel. Afterwards the
  //! active ones are those that moved and their neighbours.
  void sweep(const std::vector<std::vector<int>>& classes, const std::vector<int>& verts, std::vector<char>& active,
             std::vector<char>& moved) {
    for (const auto& cls : classes)
      tbb::parallel_for(tbb::blocked_range<size_t>(0, cls.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k < r.end(); ++k) {
          const int i = cls[k];
          moved[i] = active[i] && newton(i);
        }
      });
    tbb::parallel_for(size_t{0}, verts.size(), [&](size_t k) {
      const int i = verts[k];
      char a = moved[i];
      for (size_t n = 0; n < vf[i].size() && !a; ++n)
        for (int x : tris[vf[i][n]]) a |= moved[x];
      active[i] = a;
    });
  }

  // Sobolev-preconditioned gradient steps: the reference Dirichlet form (+ a little mass) is the
  // metric, factorized once per call of optimize(); these move large regions at once, which
  // local sweeps cannot (e.g. area flowing from a wine glass's stem to its bowl).
  struct Global {
    std::vector<int> index;
    SparseCholesky own;
    SparseCholesky* chol = &own;
    double step = 1.0;
    std::vector<Vec3> backup;
  };

  void prepare_global(const std::vector<int>& verts, const std::vector<int>& faces, Global& G) const {
    G.index.assign(vf.size(), -1);
    for (size_t k = 0; k < verts.size(); ++k) G.index[verts[k]] = static_cast<int>(k);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(3 * faces.size() + verts.size());
    std::vector<double> diag(verts.size(), 0.0);
    double trace = 0, m = 0;
    for (int f : faces) {
      const Tri& t = tris[f];
      for (int s = 0; s < 3; ++s) {
        const int a = G.index[t[(s + 1) % 3]], b = G.index[t[(s + 2) % 3]];
        const double w = cot[f][s];
        trip.emplace_back(std::max(a, b), std::min(a, b), -w);
        diag[a] += w;
        diag[b] += w;
        trace += 2 * w;
      }
    }
    for (int x : verts) m += mass[x];
    const double mu = 1e-3 * trace / std::max(m, 1e-300);
    for (size_t k = 0; k < verts.size(); ++k)
      trip.emplace_back(k, k, diag[k] + mu * mass[verts[k]] + 1e-12 * trace / static_cast<double>(verts.size()));
    Eigen::SparseMatrix<double> A(verts.size(), verts.size());
    A.setFromTriplets(trip.begin(), trip.end());
    G.chol->factorize(A);
  }

  bool global_step(const std::vector<int>& verts, const std::vector<int>& faces, Global& G, double& e) {
    const size_t n = verts.size();
    Eigen::MatrixXd grad(n, 3);
    tbb::parallel_for(size_t{0}, n, [&](size_t k) {
      double ek, reach;
      Vec3 g;
      derivatives(verts[k], ek, g, nullptr, nullptr, reach);
      const Vec3& x = X[verts[k]];
      // A face too thin for double precision (a rounds to 0) gives no usable gradient: that
      // vertex sits this step out (the local sweeps still move it).
      const Vec3 gt = std::isfinite(ek) && g.allFinite() ? Vec3(g - g.dot(x) * x) : Vec3::Zero();
      grad.row(k) = gt.transpose();
    });
    Eigen::MatrixXd d = -G.chol->solve(grad);
    double slope = 0;
    for (size_t k = 0; k < n; ++k) {
      const Vec3& x = X[verts[k]];
      Vec3 dk = d.row(k).transpose();
      dk -= dk.dot(x) * x;
      d.row(k) = dk.transpose();
      slope += dk.dot(grad.row(k).transpose());
    }
    if (!(slope < 0)) return false;
    G.backup.resize(n);
    for (size_t k = 0; k < n; ++k) G.backup[k] = X[verts[k]];
    double t = std::min(1e6, 2 * G.step);
    for (int tries = 0; tries < 40; ++tries, t *= 0.5) {
      tbb::parallel_for(size_t{0}, n, [&](size_t k) {
        X[verts[k]] = (G.backup[k] + t * Vec3(d.row(k).transpose())).normalized();
      });
      const double e_new = total_energy(faces);
      if (e_new <= e + 1e-4 * t * slope && all_positive(faces)) {
        G.step = t;
        e = e_new;
        return true;
      }
    }
    for (size_t k = 0; k < n; ++k) X[verts[k]] = G.backup[k];
    G.step = t;
    return false;
  }

  //! Iterations (a global step when `global`, then a local sweep) until one lowers the energy by
  //! less than `tol` times its excess over the lower bound and less than `tol_rel` times itself,
  //! or `max` iterations. Returns the count.
  int optimize(const std::vector<int>& verts, const std::vector<int>& faces, int max, double tol, double tol_rel,
               bool global, double* energy_ratio = nullptr, SparseCholesky* solver = nullptr) {
    const auto classes = colour(verts);
    std::vector<char> active(vf.size(), 1), moved(vf.size(), 0);
    double e = total_energy(faces);
    const double bound = energy_bound(faces);
    Global G;
    if (solver) G.chol = solver;
    if (global) prepare_global(verts, faces, G);
    int n = 0;
    while (n < max) {
      const double e_old = e;
      if (global && global_step(verts, faces, G, e)) std::fill(active.begin(), active.end(), 1);
      sweep(classes, verts, active, moved);
      ++n;
      e = total_energy(faces);
      // Progress measured against what is left above the lower bound, and against the energy.
      if (!(e_old - e > std::max(tol * (e - bound), tol_rel * e))) break;
    }
    if (energy_ratio) *energy_ratio = e / bound;
    return n;
  }

 private:
  const std::vector<Vec3>& P_;
  const std::vector<Tri>* original_;
  double alpha_;
  bool area_kind_;
};

std::vector<double> fine_masses(const TriMesh& mesh, const Stretch& st) {
  std::vector<double> m(mesh.num_vertices(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int x : mesh.triangles[f]) m[x] += st.area[f] / 3;
  return m;
}

}  // namespace

std::vector<Vec3> progressive_embedding(const TriMesh& mesh, const CollapseHierarchy& h, const StretchOptions& opt,
                                        StretchStats& stats) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (h.num_vertices != nv || static_cast<int>(h.base_triangles.size()) != nf)
    throw SolverError("collapse hierarchy does not match the mesh");
  Stretch st(mesh, opt);
  st.init_storage(nv, nf);

  // Masses at full resolution, pushed down the hierarchy (each collapsed vertex shares its mass
  // equally among its neighbours), so that a coarse face stands for the surface it replaced.
  st.tris = mesh.triangles;
  for (int f = 0; f < nf; ++f) st.face_geometry(f);
  st.mass = fine_masses(mesh, st);
  std::vector<int> neighbours;  // of each record's u at its collapse, flattened
  std::vector<int> nb_begin(h.records.size() + 1, 0);
  std::vector<double> mass_u(h.records.size());
  {
    std::vector<Tri>& tris = st.tris;  // replay the collapses on connectivity only
    std::vector<int> stamp(nv, -1);
    for (size_t r = 0; r < h.records.size(); ++r) {
      const CollapseRecord& rec = h.records[r];
      auto visit = [&](const Tri& t) {
        for (int x : t)
          if (x != rec.u && stamp[x] != static_cast<int>(r)) {
            stamp[x] = static_cast<int>(r);
            neighbours.push_back(x);
          }
      };
      visit(tris[rec.dead[0]]);
      visit(tris[rec.dead[1]]);
      for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
        Tri& t = tris[h.moved_faces[k]];
        visit(t);
        t[slot_of(t, rec.u)] = rec.v;
      }
      nb_begin[r + 1] = static_cast<int>(neighbours.size());
      mass_u[r] = st.mass[rec.u];
      const double share = mass_u[r] / (nb_begin[r + 1] - nb_begin[r]);
      for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.mass[neighbours[k]] += share;
    }
  }
  if (st.tris != h.base_triangles) throw SolverError("collapse hierarchy does not match the mesh");

  std::vector<int> verts, faces;
  std::vector<char> vert_alive(nv, 1);
  for (const CollapseRecord& r : h.records) vert_alive[r.u] = 0;
  for (int x = 0; x < nv; ++x)
    if (vert_alive[x]) verts.push_back(x);
  for (int f = 0; f < nf; ++f)
    if (h.base_alive[f]) {
      faces.push_back(f);
      for (int x : st.tris[f]) st.vf[x].push_back(f);
    }
  if (verts.size() != 4 || faces.size() != 4) throw SolverError("simplification did not end at a tetrahedron");

  // The base: a regular tetrahedron, mirrored if its faces come out clockwise.
  const double s3 = 1.0 / std::sqrt(3.0);
  const Vec3 corners[4] = {Vec3(s3, s3, s3), Vec3(s3, -s3, -s3), Vec3(-s3, s3, -s3), Vec3(-s3, -s3, s3)};
  for (int k = 0; k < 4; ++k) st.X[verts[k]] = corners[k];
  {
    const Tri& t = st.tris[faces[0]];
    if (st.X[t[0]].dot(st.X[t[1]].cross(st.X[t[2]])) < 0) std::swap(st.X[verts[0]], st.X[verts[1]]);
  }
  st.recompute(verts, faces);
  st.optimize(verts, faces, 3 * kLevelSweeps, kLevelTolerance, kLevelRelTolerance, true);

  auto t_split = std::chrono::steady_clock::now();
  std::vector<int> moved_mark(nf, -1);
  size_t next_level = 6, next_global = 6;
  // Undo collapse r (u's faces get u back, the two faces on uv come back) and redo it; a redo
  // restores the coarse state exactly, so that a repair can run on a valid map.
  auto undo = [&](int r) {
    const CollapseRecord& rec = h.records[r];
    const int u = rec.u, v = rec.v;
    for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
      const int f = h.moved_faces[k];
      st.tris[f][slot_of(st.tris[f], v)] = u;
      moved_mark[f] = r;
      st.vf[u].push_back(f);
    }
    st.vf[v].erase(std::remove_if(st.vf[v].begin(), st.vf[v].end(), [&](int f) { return moved_mark[f] == r; }),
                   st.vf[v].end());
    for (int f : rec.dead) {
      faces.push_back(f);
      for (int x : st.tris[f]) st.vf[x].push_back(f);
    }
    verts.push_back(u);
    st.mass[u] = mass_u[r];
    const double share = mass_u[r] / (nb_begin[r + 1] - nb_begin[r]);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.mass[neighbours[k]] -= share;
    // Reference data around the split (the rest is refreshed at the next level).
    for (int f : st.vf[u]) st.face_geometry(f);
    st.vertex_sum(u);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.vertex_sum(neighbours[k]);
    for (int f : st.vf[u]) st.face_rep(f);
    for (int f : st.vf[v]) st.face_rep(f);
  };
  auto redo = [&](int r) {
    const CollapseRecord& rec = h.records[r];
    const int u = rec.u, v = rec.v;
    for (int f : rec.dead)
      for (int x : st.tris[f]) st.vf[x].erase(std::find(st.vf[x].begin(), st.vf[x].end(), f));
    faces.resize(faces.size() - 2);
    verts.pop_back();
    for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
      const int f = h.moved_faces[k];
      st.tris[f][slot_of(st.tris[f], u)] = v;
      st.vf[v].push_back(f);
    }
    st.vf[u].clear();
    const double share = mass_u[r] / (nb_begin[r + 1] - nb_begin[r]);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.mass[neighbours[k]] += share;
    for (int f : st.vf[v]) st.face_geometry(f);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.vertex_sum(neighbours[k]);
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k)
      for (int f : st.vf[neighbours[k]]) st.face_rep(f);
  };

  for (int r = static_cast<int>(h.records.size()) - 1; r >= 0; --r) {
    const CollapseRecord& rec = h.records[r];
    const int u = rec.u, v = rec.v;
    undo(r);

    // Place u in the sector of v that u's faces cover (from w, where face (u, v, w) is), on its
    // bisector, close enough to v: the sector is < 2π, so some offset makes every face positive.
    // Then push it out along the bisector while that lowers the energy (a thin sector would
    // otherwise leave u's faces near-degenerate, and the next split near them even thinner).
    int w_start = -1;
    for (int f : rec.dead) {
      const Tri& t = st.tris[f];
      const int s = slot_of(t, u);
      if (t[(s + 1) % 3] == v) w_start = t[(s + 2) % 3];
    }
    auto place = [&]() {
      const Vec3 xv = st.X[v];
      auto tangent = [&](int x) { return Vec3(st.X[x] - st.X[x].dot(xv) * xv); };
      double sector = 0, nearest = kInf;
      for (int k = rec.moved_begin; k < rec.moved_end; ++k) {
        const Tri& t = st.tris[h.moved_faces[k]];
        const int s = slot_of(t, u);
        const Vec3 tp = tangent(t[(s + 1) % 3]), tq = tangent(t[(s + 2) % 3]);
        sector += std::atan2(xv.dot(tp.cross(tq)), tp.dot(tq));
      }
      for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k)
        if (neighbours[k] != v) nearest = std::min(nearest, (st.X[neighbours[k]] - xv).norm());
      const Vec3 t0 = tangent(w_start).normalized();
      const Vec3 t90 = xv.cross(t0);
      for (double fraction : {0.5, 0.25, 0.75}) {
        const double phi = fraction * sector;
        const Vec3 d = std::cos(phi) * t0 + std::sin(phi) * t90;
        double eps = 0.25 * nearest;
        for (int tries = 0; tries < 100; ++tries, eps *= 0.5) {
          const Vec3 x = (xv + eps * d).normalized();
          if (x == xv) break;
          if (!st.positive_at(u, x)) continue;
          st.X[u] = x;
          double e = st.vertex_energy(u, x);
          for (int grow = 0; grow < 60; ++grow) {
            eps *= 2;
            const Vec3 y = (xv + eps * d).normalized();
            const double ey = st.vertex_energy(u, y);
            if (!(ey < e) || !st.positive_at(u, y)) break;
            st.X[u] = y;
            e = ey;
          }
          return true;
        }
        ++stats.retried_splits;
      }
      return false;
    };
    bool placed = place();
    for (int repair = 0; repair < 2 && !placed; ++repair) {
      // v's neighbourhood is too thin for double precision: back to the coarse state, optimize
      // around v (then, if that was not enough, everything), and try again.
      redo(r);
      if (repair == 0) {
        for (int sweep = 0; sweep < 5; ++sweep)
          for (int f : st.vf[v])
            for (int x : st.tris[f]) st.newton(x);
      } else {
        st.recompute(verts, faces);
        st.optimize(verts, faces, kLevelSweeps, kLevelTolerance, kLevelRelTolerance, true);
      }
      undo(r);
      placed = place();
      ++stats.repaired_splits;
    }
    if (!placed) throw SolverError("vertex split " + std::to_string(u) + " could not be placed without a flip");

    // Jump towards the centroid of u's neighbours (the valid region is convex, so the first valid
    // point along the way is a valid start), then a few Newton steps on u and v.
    {
      Vec3 c = Vec3::Zero();
      for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) c += st.X[neighbours[k]];
      const Vec3 from = st.X[u];
      const double e0 = st.vertex_energy(u, from);
      for (double t = 1.0; t > 1e-3; t *= 0.5) {
        const Vec3 x = ((1 - t) * from + t * c.normalized()).normalized();
        if (st.vertex_energy(u, x) < e0 && st.positive_at(u, x)) {
          st.X[u] = x;
          break;
        }
      }
    }
    for (int it = 0; it < 4; ++it)
      if (!st.newton(u)) break;
    // Then its whole ring: a vertex that many collapses went into (a hub) must make room as its
    // fan is split again, or its faces thin out split after split.
    for (int k = nb_begin[r]; k < nb_begin[r + 1]; ++k) st.newton(neighbours[k]);
    st.newton(u);

    if (verts.size() >= next_level && r > 0) {
      stats.split_seconds += seconds_since(t_split);
      const auto t_level = std::chrono::steady_clock::now();
      st.recompute(verts, faces);
      // A factorization only when the size doubled, and not in the last levels (the final
      // optimization has global steps).
      const bool global = verts.size() >= next_global && verts.size() <= kGlobalLevels * nv;
      if (global) next_global = 2 * verts.size();
      st.optimize(verts, faces, verts.size() < 2000 ? 3 * kLevelSweeps : kLevelSweeps, kLevelTolerance,
                  kLevelRelTolerance, global);
      next_level = static_cast<size_t>(kGrowth * static_cast<double>(verts.size())) + 1;
      report_progress(opt.progress, "sphere map: refining", static_cast<double>(verts.size()) / nv);
      stats.level_seconds += seconds_since(t_level);
      t_split = std::chrono::steady_clock::now();
    }
  }
  stats.split_seconds += seconds_since(t_split);
  report_progress(opt.progress, "sphere map: optimizing", 0.0);
  const auto t_final = std::chrono::steady_clock::now();
  st.recompute(verts, faces);
  stats.iterations = st.optimize(verts, faces, opt.max_iterations, opt.tolerance, kFinalRelShare * opt.tolerance,
                                 true, &stats.energy, opt.final_solver);
  stats.final_seconds = seconds_since(t_final);
  return std::move(st.X);
}

StretchStats optimize_stretch(const TriMesh& mesh, std::vector<Vec3>& u, const StretchOptions& opt) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  Stretch st(mesh, opt);
  st.init_storage(nv, nf);
  st.tris = mesh.triangles;
  std::vector<int> verts(nv), faces(nf);
  for (int x = 0; x < nv; ++x) verts[x] = x;
  for (int f = 0; f < nf; ++f) {
    faces[f] = f;
    for (int x : st.tris[f]) st.vf[x].push_back(f);
    st.face_geometry(f);
  }
  st.mass = fine_masses(mesh, st);
  st.X = u;
  st.recompute(verts, faces);
  StretchStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  stats.iterations = st.optimize(verts, faces, opt.max_iterations, opt.tolerance, kFinalRelShare * opt.tolerance,
                                 true, &stats.energy, opt.final_solver);
  stats.final_seconds = seconds_since(t0);
  u = std::move(st.X);
  return stats;
}

}  // namespace mm::detail
