#pragma once
//! The 3D morphing spaces (REFERENCE §4): barycentric coordinates in a tetrahedron, generalized
//! ones in a convex polyhedron (3D Wachspress, 3D mean value), and the regular solids of n objects.
//! Conventions as polygon_space.h: a polyhedron's faces are vertex-index cycles, counter-clockwise
//! seen from outside; a point on the boundary gets the coordinates of the piece it lies on.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/blend/polygon_space.h"

namespace mm {

//! A convex polyhedron: vertices and polygonal faces (vertex cycles, counter-clockwise seen from
//! outside). Every vertex is a corner (no three collinear on an edge, no two faces coplanar).
struct ConvexPolyhedron {
  std::vector<Vec3> vertices;           //!< #n
  std::vector<std::vector<int>> faces;  //!< #F vertex cycles, CCW from outside
};

enum class PolyhedronCoordinates {
  wachspress,  //!< 3D Wachspress by the polar dual (Ju, Schaefer, Warren, Desbrun 2005)
  mean_value,  //!< 3D mean value (Ju, Schaefer, Warren 2005); triangular faces only
};
[[nodiscard]] std::string to_string(PolyhedronCoordinates kind);
//! "wachspress" or "mean-value". \throw InvalidInput otherwise.
[[nodiscard]] PolyhedronCoordinates parse_polyhedron_coordinates(std::string_view name);

//! The convex hull of `points` with every point a corner of it, faces merged across coplanar
//! triangles. \throw InvalidInput when fewer than 4 points, all coplanar, or a point is not a
//! corner of the hull (inside it, or on an edge or face).
[[nodiscard]] ConvexPolyhedron convex_polyhedron(const std::vector<Vec3>& points);

//! The 3D morphing space for n objects: a regular solid inscribed in the unit sphere, n = 4
//! (tetrahedron), 6 (octahedron), 8 (cube), 12 (icosahedron) or 20 (dodecahedron), with z up.
//! Objects are numbered from the top down by height, each layer counter-clockwise (seen from
//! above) by angle from the +y axis. The tetrahedron: object 0 at (0, 0, 1), objects 1–3 on
//! z = −1/3 at angles 90°, 210°, 330° (the thesis's picker: a horizontal slice is a triangle).
//! \throw InvalidInput for another n (message lists the valid ones).
[[nodiscard]] ConvexPolyhedron morphing_polyhedron(int n);

//! Barycentric coordinates of p in the tetrahedron t (by signed volumes; any orientation).
//! \throw InvalidInput when t is degenerate or p is outside or not finite.
[[nodiscard]] std::array<double, 4> tetrahedron_coordinates(const std::array<Vec3, 4>& t, const Vec3& p);

//! #n generalized barycentric coordinates of p in a convex polyhedron. On a face: the face's 2D
//! Wachspress coordinates (Wachspress) or its barycentric coordinates (mean value), the limits of
//! the interior formulas.
//! \throw InvalidInput when p is outside or not finite, or for mean value on a polyhedron with
//! non-triangular faces (coplanar triangles make its formula ill-conditioned near those faces).
[[nodiscard]] std::vector<double> polyhedron_coordinates(
    const ConvexPolyhedron& polyhedron, const Vec3& p, PolyhedronCoordinates kind = PolyhedronCoordinates::wachspress);

//! The point of the closed polyhedron nearest to p (p itself when inside).
[[nodiscard]] Vec3 closest_point_in_polyhedron(const ConvexPolyhedron& polyhedron, const Vec3& p);

struct PolyhedronSpaceOptions {
  PolyhedronCoordinates coordinates = PolyhedronCoordinates::wachspress;
  bool clamp = false;  //!< a point outside moves to the nearest boundary point instead of throwing
};

//! Weights of n objects from a point of morphing_polyhedron(n). For n = 4 every kind gives the
//! tetrahedron's barycentric coordinates (coordinates in a simplex are unique); mean value is
//! for n = 4, 6, 12 (triangular faces).
//! \throw InvalidInput for an unsupported n, a point outside (without clamp), a non-finite point.
[[nodiscard]] SpaceWeights<Vec3> polyhedron_weights(int n, const Vec3& p, const PolyhedronSpaceOptions& options = {});

}  // namespace mm
