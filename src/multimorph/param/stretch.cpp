// The distortion energy of a sphere map and its flip-free optimizer (detail/stretch.h).
#include "multimorph/param/detail/stretch.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "multimorph/core/sphere_predicates.h"
#include "multimorph/param/detail/collapse_hierarchy.h"

namespace mm::detail {
namespace {

constexpr double kMinQuality = 1e-3;       // input triangles are fattened up to this shape quality
constexpr double kCoarseMinQuality = 0.3;  // faces made by collapses, to this
constexpr double kMoved = 1e-8;            // a move below this (squared, relative to the ring) counts as still
constexpr double kDetFloor = 1e-12;        // the energy treats det J below this as this

//! Unit tangent basis (t1, t2) at unit vector x with t1 x t2 = x.
void tangent_basis(const Vec3& x, Vec3& t1, Vec3& t2) {
  const Vec3 a = std::abs(x.x()) < 0.6 ? Vec3::UnitX() : (std::abs(x.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  t1 = a.cross(x).normalized();
  t2 = x.cross(t1);
}

//! χ(a, ε) = (a + √(ε² + a²)) / 2, the regularized map area of untangling (Stretch::untangle); for
//! a < 0 written without cancellation: ε² / (2 (√(ε² + a²) - a)).
double regularized_area(double a, double eps) {
  const double r = std::hypot(eps, a);
  return a >= 0 ? 0.5 * (a + r) : 0.5 * eps * eps / (r - a);
}

}  // namespace

void Stretch::init_storage(int nv, int nf) {
  vf.assign(nv, {});
  X.assign(nv, Vec3::UnitZ());
  mass.assign(nv, 0.0);
  S.assign(nv, 0.0);
  area.assign(nf, 0.0);
  cot.assign(nf, {0, 0, 0});
  rep.assign(nf, 0.0);
}

void Stretch::face_geometry(int f) {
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

void Stretch::vertex_sum(int x) {
  double s = 0;
  for (int f : vf[x]) s += area[f];
  S[x] = s;
}

void Stretch::face_rep(int f) {
  double r = 0;
  for (int x : tris[f])
    if (S[x] > 0) r += mass[x] * area[f] / S[x];
  rep[f] = r;
}

Stretch::Kernel Stretch::kernel(double w, double a, double k) const {
  if (!(k > 0)) return {0, 0, 0, 0, 0};  // a face that stands for no surface
  if (untangle > 0) {
    // χ(a, ε) and its first two derivatives in a.
    const double eps = untangle * k, r = std::hypot(eps, a);
    const double chi = regularized_area(a, eps);
    const double d1 = chi / r, d2 = 0.5 * eps * eps / (r * r * r);
    if (area_kind_) {
      // (α k w + k² + a²) / χ: Garanzha et al.'s (det² + 1) / χ with the angle term; its a² part
      // sums to a constant on a bijective map, but here it keeps faces from growing without cost
      // while their neighbours stay inside out.
      const double n = alpha_ * k * w + k * k + a * a, ic = 1 / chi;
      const double e = n * ic, n_a = 2 * a;
      const double e_a = n_a * ic - n * d1 * ic * ic;
      const double e_aa = 2 * ic - 2 * n_a * d1 * ic * ic - n * d2 * ic * ic + 2 * n * d1 * d1 * ic * ic * ic;
      return {e, alpha_ * k * ic, e_a, -alpha_ * k * d1 * ic * ic, e_aa};
    }
    const Kernel q = barrier(w, chi, k);
    return {q.e, q.e_w, q.e_a * d1, q.e_wa * d1, q.e_aa * d1 * d1 + q.e_a * d2};
  }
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

Stretch::Kernel Stretch::barrier(double w, double a, double k) const {
  const double ia = 1.0 / a;
  if (area_kind_) {
    const double p = alpha_ * k * w + k * k;
    return {p * ia, alpha_ * k * ia, -p * ia * ia, -alpha_ * k * ia * ia, 2 * p * ia * ia * ia};
  }
  const double kk = k * k;
  return {w * (alpha_ + kk * ia * ia), alpha_ + kk * ia * ia, -2 * w * kk * ia * ia * ia, -2 * kk * ia * ia * ia,
          6 * w * kk * ia * ia * ia * ia};
}

double Stretch::face_energy(int f, int s, const Vec3& xi) const {
  const Tri& t = tris[f];
  const Vec3& xj = X[t[(s + 1) % 3]];
  const Vec3& xk = X[t[(s + 2) % 3]];
  const double a = 0.5 * xi.dot(xj.cross(xk));
  const auto& c = cot[f];
  const double w = 0.5 * (c[(s + 2) % 3] * (xi - xj).squaredNorm() + c[s] * (xj - xk).squaredNorm() +
                          c[(s + 1) % 3] * (xk - xi).squaredNorm());
  return kernel(w, a, scale * rep[f]).e;
}

double Stretch::vertex_energy(int i, const Vec3& xi) const {
  double e = 0;
  for (int f : vf[i]) e += face_energy(f, slot_of(tris[f], i), xi);
  if (!target.empty()) e += pull[i] * (xi - target[i]).squaredNorm();
  return e;
}

bool Stretch::positive_at(int i, const Vec3& xi) const {
  for (int f : vf[i]) {
    const Tri& t = tris[f];
    const int s = slot_of(t, i);
    if (orientation_on_sphere(xi, X[t[(s + 1) % 3]], X[t[(s + 2) % 3]]) <= 0) return false;
  }
  return true;
}

void Stretch::derivatives(int i, double& e, Vec3& g, const Eigen::Matrix<double, 3, 2>* T, Eigen::Matrix2d* H,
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
  if (!target.empty() && pull[i] > 0) {
    const Vec3 d = xi - target[i];
    e += pull[i] * d.squaredNorm();
    g += 2 * pull[i] * d;
    if (H) (*H) += 2 * pull[i] * Eigen::Matrix2d::Identity();
  }
  if (H) (*H)(1, 0) = (*H)(0, 1);
}

bool Stretch::newton(int i) {
  if (is_pinned(i)) return false;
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
    if (!(vertex_energy(i, x) <= e0 + 1e-4 * t * slope) || (untangle == 0 && !positive_at(i, x))) continue;
    X[i] = x;
    return (x - xi).squaredNorm() > kMoved * reach;
  }
  return false;
}

void Stretch::recompute(const std::vector<int>& verts, const std::vector<int>& faces) {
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

double Stretch::total_energy(const std::vector<int>& faces) const {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, faces.size(), 4096), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double e) {
        for (size_t i = r.begin(); i < r.end(); ++i) e += face_energy(faces[i]);
        return e;
      },
      std::plus<>());
}

double Stretch::pull_energy(const std::vector<int>& verts) const {
  if (target.empty()) return 0.0;
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, verts.size(), 4096), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double e) {
        for (size_t k = r.begin(); k < r.end(); ++k)
          e += pull[verts[k]] * (X[verts[k]] - target[verts[k]]).squaredNorm();
        return e;
      },
      std::plus<>());
}

double Stretch::energy_bound(const std::vector<int>& faces) const {
  double a = 0;
  for (int f : faces) a += scale * rep[f];
  return (area_kind_ ? 2 * alpha_ + 1 : 4 * std::sqrt(alpha_)) * a;
}

bool Stretch::all_positive(const std::vector<int>& faces) const {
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

std::vector<std::vector<int>> Stretch::colour(const std::vector<int>& verts) const {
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
      if (u == c)
        ++c;
      else if (u > c)
        break;
    }
    col[i] = c;
    if (c >= static_cast<int>(classes.size())) classes.resize(c + 1);
    classes[c].push_back(i);
  }
  return classes;
}

void Stretch::sweep(const std::vector<std::vector<int>>& classes, const std::vector<int>& verts,
                    std::vector<char>& active, std::vector<char>& moved) {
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

void Stretch::prepare_global(const std::vector<int>& verts, const std::vector<int>& faces, Global& G) const {
  G.index.assign(vf.size(), -1);
  for (size_t k = 0; k < verts.size(); ++k) G.index[verts[k]] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(3 * faces.size() + verts.size());
  std::vector<double> diag(verts.size(), 0.0);
  double trace = 0, m = 0;
  for (int f : faces) {
    const Tri& t = tris[f];
    for (int s = 0; s < 3; ++s) {
      // A vertex outside `verts` (pinned: untangle_stretch's region border) is a fixed boundary.
      const int a = G.index[t[(s + 1) % 3]], b = G.index[t[(s + 2) % 3]];
      const double w = cot[f][s];
      if (a >= 0 && b >= 0) trip.emplace_back(std::max(a, b), std::min(a, b), -w);
      if (a >= 0) diag[a] += w, trace += w;
      if (b >= 0) diag[b] += w, trace += w;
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

bool Stretch::global_step(const std::vector<int>& verts, const std::vector<int>& faces, Global& G, double& e) {
  const size_t n = verts.size();
  Eigen::MatrixXd grad(n, 3);
  tbb::parallel_for(size_t{0}, n, [&](size_t k) {
    double ek, reach;
    Vec3 g;
    derivatives(verts[k], ek, g, nullptr, nullptr, reach);
    const Vec3& x = X[verts[k]];
    // A face too thin for double precision (a rounds to 0) gives no usable gradient: that
    // vertex sits this step out (the local sweeps still move it).
    const Vec3 gt = std::isfinite(ek) && g.allFinite() && !is_pinned(verts[k]) ? Vec3(g - g.dot(x) * x) : Vec3::Zero();
    grad.row(k) = gt.transpose();
  });
  Eigen::MatrixXd d = -G.chol->solve(grad);
  double slope = 0;
  for (size_t k = 0; k < n; ++k) {
    const Vec3& x = X[verts[k]];
    Vec3 dk = is_pinned(verts[k]) ? Vec3::Zero() : Vec3(d.row(k).transpose());
    dk -= dk.dot(x) * x;
    d.row(k) = dk.transpose();
    slope += dk.dot(grad.row(k).transpose());
  }
  if (!(slope < 0)) return false;
  G.backup.resize(n);
  for (size_t k = 0; k < n; ++k) G.backup[k] = X[verts[k]];
  double t = std::min(1e6, 2 * G.step);
  for (int tries = 0; tries < 40; ++tries, t *= 0.5) {
    tbb::parallel_for(size_t{0}, n,
                      [&](size_t k) { X[verts[k]] = (G.backup[k] + t * Vec3(d.row(k).transpose())).normalized(); });
    const double e_new = energy(verts, faces);
    if (e_new <= e + 1e-4 * t * slope && (untangle > 0 || all_positive(faces))) {
      G.step = t;
      e = e_new;
      return true;
    }
  }
  for (size_t k = 0; k < n; ++k) X[verts[k]] = G.backup[k];
  G.step = t;
  return false;
}

int Stretch::optimize(const std::vector<int>& verts, const std::vector<int>& faces, int max, double tol, double tol_rel,
                      bool global, double* energy_ratio, SparseCholesky* solver) {
  double e = energy(verts, faces);
  const double bound = energy_bound(faces);
  if (max <= 0) {  // the energy alone (a distortion measured): no colouring, no factorization
    if (energy_ratio) *energy_ratio = e / bound;
    return 0;
  }
  const auto classes = colour(verts);
  std::vector<char> active(vf.size(), 1), moved(vf.size(), 0);
  Global G;
  if (solver) G.chol = solver;
  if (global) prepare_global(verts, faces, G);
  int n = 0;
  while (n < max) {
    const double e_old = e;
    if (global && global_step(verts, faces, G, e)) std::fill(active.begin(), active.end(), 1);
    sweep(classes, verts, active, moved);
    ++n;
    e = energy(verts, faces);
    // Progress measured against what is left above the lower bound, and against the energy.
    if (!(e_old - e > std::max(tol * (e - bound), tol_rel * e))) break;
  }
  if (energy_ratio) *energy_ratio = e / bound;
  return n;
}

std::vector<double> fine_masses(const TriMesh& mesh, const Stretch& st) {
  std::vector<double> m(mesh.num_vertices(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int x : mesh.triangles[f]) m[x] += st.area[f] / 3;
  return m;
}

void init_full(Stretch& st, const TriMesh& mesh, const std::vector<Vec3>& u) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  st.init_storage(nv, nf);
  st.tris = mesh.triangles;
  for (int f = 0; f < nf; ++f) {
    for (int x : st.tris[f]) st.vf[x].push_back(f);
    st.face_geometry(f);
  }
  st.mass = fine_masses(mesh, st);
  st.X = u;
}

void set_targets(Stretch& st, const StretchOptions& o) {
  if (!o.targets || o.targets->empty()) return;
  const size_t n = o.targets->size();
  double total = 0;
  for (double w : *o.target_weights) total += w;
  if (!(total > 0)) return;
  // The energy's lower bound on the unit sphere (area 4π): (2α + 1) or 4√α per unit of area.
  const double bound = 4 * std::numbers::pi *
                       (o.kind == StretchKind::AreaAndAngle ? 2 * o.angle_weight + 1 : 4 * std::sqrt(o.angle_weight));
  st.target.resize(n);
  st.pull.resize(n);
  for (size_t v = 0; v < n; ++v) {
    st.target[v] = (*o.targets)[v].normalized();
    st.pull[v] = o.target_strength * bound * (*o.target_weights)[v] / total;
  }
}

StretchStats optimize_stretch(const TriMesh& mesh, std::vector<Vec3>& u, const StretchOptions& opt) {
  Stretch st(mesh, opt);
  init_full(st, mesh, u);
  set_targets(st, opt);
  std::vector<int> verts(mesh.num_vertices()), faces(mesh.num_faces());
  for (size_t x = 0; x < verts.size(); ++x) verts[x] = static_cast<int>(x);
  for (size_t f = 0; f < faces.size(); ++f) faces[f] = static_cast<int>(f);
  st.recompute(verts, faces);
  StretchStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  stats.iterations = st.optimize(verts, faces, opt.max_iterations, opt.tolerance, kFinalRelShare * opt.tolerance, true,
                                 &stats.energy, opt.final_solver);
  stats.final_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  u = std::move(st.X);
  return stats;
}

bool untangle_stretch(const TriMesh& mesh, std::vector<Vec3>& u, const StretchOptions& opt) {
  constexpr int kGrowths = 4;  // a region that will not open grows by kRings rings, this many times
  constexpr int kRings = 2;
  constexpr int kRounds = 30;  // ε updates per region
  // Folds multiply while ε is large and the region flows; once ε is below kStallEpsilon, kStall
  // rounds without fewer folded faces mean the region is too small to open (then it grows).
  constexpr int kStall = 3;
  constexpr double kStallEpsilon = 1e-4;
  constexpr int kSweeps = 4;  // local sweeps per ε (10: as good, 1.1-1.3x the time)
  // ε starts at det J = 1 (the area-equalized face) and falls at least by half a round (the
  // paper's σ >= 0.1 took 30 rounds to fall from 25 to 2 on the camel's targets, unopened).
  constexpr double kStartEpsilon = 1, kMinDecrease = 0.5;
  Stretch st(mesh, opt);
  init_full(st, mesh, u);
  set_targets(st, opt);
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<int> all_verts(nv), all_faces(nf);
  for (int x = 0; x < nv; ++x) all_verts[x] = x;
  for (int f = 0; f < nf; ++f) all_faces[f] = f;
  st.recompute(all_verts, all_faces);
  const auto positive = [&](int f) {
    const Tri& t = st.tris[f];
    return orientation_on_sphere(st.X[t[0]], st.X[t[1]], st.X[t[2]]) > 0;
  };
  std::vector<char> in_region(nv, 0), active(nv, 0), moved(nv, 0);
  for (int growth = 0; growth < kGrowths; ++growth) {
    // The region: the corners of the faces still folded and kRings rings around them per growth. A
    // region that did not open grows around the folds it left only (the man's re-triangulated copy:
    // 4 of 3664 left after the first region's rounds, whose 8585 vertices took 0.39 s; that region
    // grown took 0.27 s more, the 117 vertices around the four 0.002 s).
    bool folded = false;
    std::fill(in_region.begin(), in_region.end(), 0);
    for (int f = 0; f < nf; ++f)
      if (!positive(f)) {
        folded = true;
        for (int x : st.tris[f]) in_region[x] = 1;
      }
    if (!folded) break;
    for (int ring = 0; ring < kRings * (growth + 1); ++ring) {
      const std::vector<char> before = in_region;
      for (int x = 0; x < nv; ++x)
        if (before[x])
          for (int f : st.vf[x])
            for (int y : st.tris[f]) in_region[y] = 1;
    }
    std::vector<int> verts, faces;
    for (int x = 0; x < nv; ++x)
      if (in_region[x]) verts.push_back(x);
    for (int f = 0; f < nf; ++f) {
      const Tri& t = st.tris[f];
      if (in_region[t[0]] || in_region[t[1]] || in_region[t[2]]) faces.push_back(f);
    }
    st.pinned.assign(nv, 1);
    for (int x : verts) st.pinned[x] = 0;
    const auto classes = st.colour(verts);
    Stretch::Global global;
    st.prepare_global(verts, faces, global);
    const auto folded_count = [&] {
      return static_cast<int>(std::count_if(faces.begin(), faces.end(), [&](int f) { return !positive(f); }));
    };
    const auto smallest_det = [&] {  // over the region, of det J = a / k
      double d = std::numeric_limits<double>::infinity();
      for (int f : faces) {
        const Tri& t = st.tris[f];
        const double k = st.scale * st.rep[f];
        if (k > 0) d = std::min(d, 0.5 * st.X[t[0]].dot(st.X[t[1]].cross(st.X[t[2]])) / k);
      }
      return d;
    };
    st.untangle = kStartEpsilon;
    int fewest = folded_count(), since = 0;
    for (int round = 0; round < kRounds && since < kStall; ++round) {
      const double e_before = st.energy(verts, faces);
      double e = e_before;
      st.global_step(verts, faces, global, e);
      for (int x : verts) active[x] = 1;
      for (int s = 0; s < kSweeps && std::any_of(verts.begin(), verts.end(), [&](int x) { return active[x] != 0; });
           ++s)
        st.sweep(classes, verts, active, moved);
      const int now = folded_count();
      if (now == 0) break;
      since = now < fewest || st.untangle > kStallEpsilon ? 0 : since + 1;
      fewest = std::min(fewest, now);
      // ε so that the most inside-out face's χ falls by the energy's relative decrease (at least
      // kMinDecrease): χ(d, ε) = μ when ε = 2 √(μ (μ - d)).
      const double d_min = smallest_det();
      const double sigma = std::max(1 - st.energy(verts, faces) / e_before, kMinDecrease);
      const double mu = (1 - sigma) * regularized_area(d_min, st.untangle);
      st.untangle = d_min < mu ? std::max(2 * std::sqrt(mu * (mu - d_min)), 1e-12) : 1e-12;
    }
  }
  const bool untangled = st.all_positive(all_faces);
  if (untangled) u = std::move(st.X);
  return untangled;
}

}  // namespace mm::detail
