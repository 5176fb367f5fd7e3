#include "multimorph/core/sphere_predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <limits>

namespace mm {

int orientation_on_sphere(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Fast path: a floating-point filter with a conservative error bound on the 3x3 determinant,
  // |det| > 1e-14 |a| |b| |c|, compared squared (no square roots: this runs in every map's line
  // search); a bound that underflows or overflows goes to the exact predicate.
  const double det = a.dot(b.cross(c));
  const double bound2 = 1e-28 * (a.squaredNorm() * b.squaredNorm() * c.squaredNorm());
  if (det * det > bound2 && bound2 >= std::numeric_limits<double>::min()) return det > 0 ? 1 : -1;
  // Orientation of (origin, a, b, c): CGAL's filtered exact predicate.
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const K::Point_3 o(0, 0, 0);
  const auto s = CGAL::orientation(o, K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()),
                                   K::Point_3(c.x(), c.y(), c.z()));
  // CGAL's orientation(p,q,r,s) is positive when s is on the positive side of plane (p,q,r), i.e.
  // det[q-p, r-p, s-p] > 0 = det[a, b, c].
  return s == CGAL::POSITIVE ? 1 : (s == CGAL::NEGATIVE ? -1 : 0);
}

double spherical_triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
}

}  // namespace mm
