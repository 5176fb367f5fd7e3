#pragma once
// What the tests of the morphing spaces' coordinates share: Σλ = 1, Σλq = p, λ ≥ 0 at points
// drawn inside a convex hull.
#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace mm::test {

constexpr double kEps = 1e-12;

template <class P>
P combine(const std::vector<double>& l, const std::vector<P>& q) {
  P p = P::Zero();
  for (size_t i = 0; i < q.size(); ++i) p += l[i] * q[i];
  return p;
}

inline double sum(const std::vector<double>& l) {
  double s = 0;
  for (double x : l) s += x;
  return s;
}

// Checks Σλ = 1, Σλq = p, λ ≥ 0.
template <class P>
void expect_coordinates(const std::vector<double>& l, const std::vector<P>& q, const P& p, bool nonnegative = true) {
  ASSERT_EQ(l.size(), q.size());
  EXPECT_NEAR(sum(l), 1.0, kEps);
  EXPECT_LE((combine(l, q) - p).norm(), kEps) << "linear precision at " << p.transpose();
  if (nonnegative)
    for (double x : l) EXPECT_GE(x, 0.0);
}

// A random point strictly inside the convex hull of q.
template <class P>
P random_inside(const std::vector<P>& q, std::mt19937& rng) {
  std::exponential_distribution<double> e(1.0);
  std::vector<double> a(q.size());
  for (double& x : a) x = e(rng) + 1e-3;
  const double s = sum(a);
  for (double& x : a) x /= s;
  return combine(a, q);
}

}  // namespace mm::test
