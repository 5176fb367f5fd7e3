#pragma once
//! Exact sign tests for points on the unit sphere. A topological decision (which side of a great
//! arc, is this triangle flipped) must never depend on rounding.
#include "multimorph/core/tri_mesh.h"

namespace mm {

//! Sign of det[a, b, c] (= a . (b x c)), decided exactly: +1, 0 or -1. Positive when a, b, c run
//! counter-clockwise seen from outside the sphere; equivalently, c lies left of the great arc a->b.
[[nodiscard]] int orientation_on_sphere(const Vec3& a, const Vec3& b, const Vec3& c);

//! Signed area of the spherical triangle with unit-vector corners a, b, c (Van Oosterom &
//! Strackee 1983); in (-2pi, 2pi), positive for counter-clockwise triangles.
[[nodiscard]] double spherical_triangle_area(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace mm
