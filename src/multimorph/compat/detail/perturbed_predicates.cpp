// The overlay's exact predicates with symbolic perturbation (see the header).
#include "multimorph/compat/detail/perturbed_predicates.h"

#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>

#include <cmath>

#include "multimorph/core/errors.h"

namespace mm::detail {
namespace {

// Orientation with symbolic perturbation. Map k is rotated by the infinitesimal angle k·eps about
// kPerturbationAxis, R_t = exp(t eps K), K x = k×x. Rotations keep determinants, so a test between maps i < j
// sees only j's rotation relative to i's, R_(j-i): in a pair test "B" is the later map, and its
// terms scale by positive powers of (j - i), which keeps their signs. det[Rp, q, r] (B-labelled
// arguments rotated) is a polynomial in eps; its sign is the sign of its first non-zero
// coefficient. The constant term is det[p, q, r]; the others are evaluated exactly in rationals
// (rare: exact zeros).

template <class NT>
using V3 = std::array<NT, 3>;

template <class NT>
V3<NT> cross(const V3<NT>& a, const V3<NT>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class NT>
NT det(const V3<NT>& a, const V3<NT>& b, const V3<NT>& c) {
  const V3<NT> bc = cross(b, c);
  return a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
}

// The coefficients of eps and 2 eps² in det[R p0, R p1, R p2], R applied to the B-labelled points.
template <class NT>
std::array<NT, 2> perturbation_terms(const std::array<Vec3, 3>& p, const std::array<bool, 3>& is_b) {
  const V3<NT> k{NT(kPerturbationAxis.x()), NT(kPerturbationAxis.y()), NT(kPerturbationAxis.z())};
  std::array<V3<NT>, 3> x, kx, kkx;
  for (int i = 0; i < 3; ++i) {
    x[i] = {NT(p[i].x()), NT(p[i].y()), NT(p[i].z())};
    kx[i] = cross(k, x[i]);
    kkx[i] = cross(k, kx[i]);
  }
  auto with = [&](int i, const V3<NT>& vi, int j = -1, const V3<NT>* vj = nullptr) {
    std::array<V3<NT>, 3> m = x;
    m[i] = vi;
    if (j >= 0) m[j] = *vj;
    return det(m[0], m[1], m[2]);
  };
  NT first(0), second(0);
  for (int i = 0; i < 3; ++i) {
    if (!is_b[i]) continue;
    first += with(i, kx[i]);
    second += with(i, kkx[i]);
    for (int j = i + 1; j < 3; ++j)
      if (is_b[j]) second += NT(2) * with(i, kx[i], j, &kx[j]);
  }
  return {first, second};
}

// The order of two crossings along an edge, when they are with edges of two different maps.
// Edge e (map i) crosses f (map j) at X = s_f (n_e × n_f), n = v0 × v1 the normal of an arc's
// plane, s_f = +1 when e's v0 lies left of f (then X lies on e's arc); Y = s_g (n_e × n_g) likewise.
// X comes first along e iff (X × Y)·n_e > 0, and (n_e×n_f)×(n_e×n_g) = n_e det[n_e, n_f, n_g], so the
// order is s_f s_g sign det[n_e, n_f, n_g]. Perturbed: det[n_e, R_a n_f, R_b n_g] with a = j − i,
// b = k − i; m! times its eps^m coefficient is  sum_{p+q=m} C(m,p) a^p b^q det[n_e, K^p n_f, K^q n_g].
// Three arcs through one point give a zero constant term; three arcs on one great circle (three
// copies of a map) zero terms up to eps^3.

constexpr int kOrderTerms = 5;  // eps^0 .. eps^4

template <class NT>
V3<NT> v3(const Vec3& p) {
  return {NT(p.x()), NT(p.y()), NT(p.z())};
}
template <class NT>
V3<NT> arc_normal(const Vec3& p, const Vec3& q) {
  return cross(v3<NT>(p), v3<NT>(q));
}

}  // namespace

// Sign of det[p0, p1, p2] when it is exactly zero: of the first non-zero perturbation term.
// Interval arithmetic decides almost always; exact rationals otherwise.
int perturbed_sign(const std::array<Vec3, 3>& p, const std::array<bool, 3>& is_b) {
  {
    const CGAL::Protect_FPU_rounding<true> rounding;
    const auto t = perturbation_terms<CGAL::Interval_nt<false>>(p, is_b);
    if (t[0].inf() > 0) return 1;
    if (t[0].sup() < 0) return -1;
    if (t[0].inf() == 0 && t[0].sup() == 0) {  // certainly zero: the next term
      if (t[1].inf() > 0) return 1;
      if (t[1].sup() < 0) return -1;
    }
  }
  const auto t = perturbation_terms<CGAL::Gmpq>(p, is_b);
  for (const auto& c : t)
    if (CGAL::sign(c) != CGAL::ZERO) return CGAL::sign(c) > 0 ? 1 : -1;
  throw SolverError("overlay: a configuration too degenerate for the perturbation (report this input)");
}

// Sign of the perturbed det[n_e, n_f, n_g] (see above); `degenerate` counts exact zeros.
int arc_normals_sign(const Arc& e, const Arc& f, const Arc& g, int a, int b, std::atomic<int>& degenerate) {
  {
    const CGAL::Protect_FPU_rounding<true> rounding;
    using I = CGAL::Interval_nt<false>;
    const I d = det(arc_normal<I>(e[0], e[1]), arc_normal<I>(f[0], f[1]), arc_normal<I>(g[0], g[1]));
    if (d.inf() > 0) return 1;
    if (d.sup() < 0) return -1;
  }
  using Q = CGAL::Gmpq;
  const V3<Q> ne = arc_normal<Q>(e[0], e[1]), k = v3<Q>(kPerturbationAxis);
  std::array<V3<Q>, kOrderTerms> kf, kg;  // K^p n_f and K^q n_g
  kf[0] = arc_normal<Q>(f[0], f[1]);
  kg[0] = arc_normal<Q>(g[0], g[1]);
  for (int p = 1; p < kOrderTerms; ++p) kf[p] = cross(k, kf[p - 1]), kg[p] = cross(k, kg[p - 1]);
  for (int m = 0; m < kOrderTerms; ++m) {
    Q c(0);
    double binomial = 1;  // C(m, p); small integers, exact in double
    for (int p = 0; p <= m; ++p) {
      c += Q(binomial * std::pow(a, p) * std::pow(b, m - p)) * det(ne, kf[p], kg[m - p]);
      binomial = binomial * (m - p) / (p + 1);
    }
    if (CGAL::sign(c) != CGAL::ZERO) return CGAL::sign(c) > 0 ? 1 : -1;
    if (m == 0) ++degenerate;
  }
  throw SolverError("overlay: three arcs too degenerate for the perturbation (report this input)");
}

}  // namespace mm::detail
