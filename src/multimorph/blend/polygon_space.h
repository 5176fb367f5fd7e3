#pragma once
//! The 2D morphing space (REFERENCE §4): generalized barycentric coordinates of a point in a
//! convex polygon (Wachspress, mean value, discrete harmonic) and the regular n-gon of n objects.
//!
//! Conventions. A polygon is a list of vertices in counter-clockwise order and must be strictly
//! convex. A polyhedron's faces are vertex-index cycles, counter-clockwise seen from outside.
//! Coordinates λ of p satisfy Σ λ_i = 1 and Σ λ_i q_i = p; a point on the boundary gets the
//! coordinates of the boundary piece it lies on (an edge: linear; a vertex: its indicator), so no
//! formula ever divides by zero. "On the boundary" means within 1e-12 × the space's diameter.
#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

using Vec2 = Eigen::Vector2d;

enum class PolygonCoordinates {
  wachspress,         //!< rational, eqs. 3.3-3.4 (Meyer, Lee, Barr, Desbrun 2002); ≥ 0 inside
  mean_value,         //!< Floater 2003; ≥ 0 inside a convex polygon
  discrete_harmonic,  //!< cotangent weights; may be < 0 inside a general convex polygon, equals
                      //!< Wachspress on polygons inscribed in a circle (the regular morphing space)
};

//! Name for messages and the CLI: "wachspress", "mean-value", "discrete-harmonic".
[[nodiscard]] std::string to_string(PolygonCoordinates kind);
//! \throw InvalidInput for another name (message lists the valid ones).
[[nodiscard]] PolygonCoordinates parse_polygon_coordinates(std::string_view name);

//! #n vertices of the regular n-gon morphing space: object i at angle 90° + 360°·i/n on the unit
//! circle (object 0 at the top, then counter-clockwise). \pre n >= 3. \throw InvalidInput.
[[nodiscard]] std::vector<Vec2> morphing_polygon(int n);

//! #n coordinates of `p` in `polygon` (#n ≥ 3 vertices, strictly convex, counter-clockwise).
//! Uses the Floater–Hormann–Kós form w_i = (r_{i+1}^k A_{i-1} − r_i^k B_i + r_{i-1}^k A_i) /
//! (A_{i-1} A_i) with k = 0 (Wachspress: the numerator is eq. 3.3's A(q_{i-1}, q_i, q_{i+1})),
//! k = 1 (mean value), k = 2 (discrete harmonic), A_i = A(p, q_i, q_{i+1}), B_i = A(p, q_{i-1}, q_{i+1}).
//! \throw InvalidInput when the polygon is not strictly convex and counter-clockwise, or p is
//! outside it or not finite.
[[nodiscard]] std::vector<double> polygon_coordinates(std::span<const Vec2> polygon, const Vec2& p,
                                                      PolygonCoordinates kind = PolygonCoordinates::wachspress);
[[nodiscard]] std::vector<double> wachspress_coordinates(std::span<const Vec2> polygon, const Vec2& p);
[[nodiscard]] std::vector<double> mean_value_coordinates(std::span<const Vec2> polygon, const Vec2& p);
[[nodiscard]] std::vector<double> discrete_harmonic_coordinates(std::span<const Vec2> polygon, const Vec2& p);

//! The point of the closed polygon nearest to p (p itself when inside). \pre as polygon_coordinates.
[[nodiscard]] Vec2 closest_point_in_polygon(std::span<const Vec2> polygon, const Vec2& p);

struct MorphingSpaceOptions {
  PolygonCoordinates coordinates = PolygonCoordinates::wachspress;  //!< 2D spaces only
  bool clamp = false;  //!< a point outside moves to the nearest boundary point instead of throwing
};

//! Weights from a point of a morphing space, and the point they were computed for.
template <class Point>
struct SpaceWeights {
  std::vector<double> weights;  //!< #n, Σ = 1, ≥ 0
  Point point;                  //!< the point used: the given one, or its clamped image
  bool clamped = false;         //!< true when the given point was outside and moved
};

//! Weights of n objects from a point of the 2D morphing space. n ≥ 3: the regular n-gon
//! (morphing_polygon). n = 2: the segment from q_0 = (0, 1) to q_1 = (0, −1) (the same angle rule
//! for n = 2), a degenerate polygon: λ = ((1 + y)/2, (1 − y)/2) for points with x = 0 and
//! |y| ≤ 1; any other point is outside (clamp: its nearest point of the segment).
//! \throw InvalidInput for n < 2, a point outside (without clamp), a non-finite point.
[[nodiscard]] SpaceWeights<Vec2> polygon_weights(int n, const Vec2& p, const MorphingSpaceOptions& options = {});

}  // namespace mm
