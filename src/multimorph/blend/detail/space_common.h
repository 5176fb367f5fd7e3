#pragma once
//! Internal to multimorph's blend stage: what the morphing spaces' coordinates share.
#include <cmath>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "multimorph/blend/polygon_space.h"

namespace mm::detail {

//! "On the boundary": within this × the space's diameter (polygon_space.h).
inline constexpr double kBoundaryTolerance = 1e-12;

//! Round-off next to 0 made 0.
inline double snap(double x) { return std::abs(x) < 1e-15 ? 0.0 : x; }

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

//! A number for messages (10 significant digits; the weight descriptions use 6).
inline std::string fmt(double x, int digits = 10) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}
//! "(x, y)" or "(x, y, z)" with fmt. Appended piece by piece ("(" + std::string&& trips GCC 12's
//! false -Wrestrict, bug 105329).
template <class Point>
std::string point_text(const Point& p, int digits = 10) {
  std::string s = "(";
  for (int i = 0; i < p.size(); ++i) {
    if (i) s += ", ";
    s += fmt(p[i], digits);
  }
  return s += ")";
}

//! Turns a clamped-away round-off (|x| below tolerance, negative) into 0 and renormalizes.
inline void tidy(std::vector<double>& w) {
  double sum = 0.0;
  for (double& x : w) {
    if (x < 0.0 && x > -1e-14) x = 0.0;
    sum += x;
  }
  for (double& x : w) x /= sum;
}

//! The polygon's diameter after checking it is strictly convex and counter-clockwise.
//! \throw InvalidInput otherwise.
double check_polygon(std::span<const Vec2> polygon);
//! The coordinates of p in a checked polygon of diameter d. \throw InvalidInput for p outside.
std::vector<double> coordinates_2d(std::span<const Vec2> q, const Vec2& p, PolygonCoordinates kind, double d);

}  // namespace mm::detail
