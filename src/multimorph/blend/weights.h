#pragma once
//! Weight definition (REFERENCE §4): independent weights, generalized barycentric coordinates of
//! a point in a morphing space (a regular n-gon, a tetrahedron, a regular polyhedron), and
//! weights from one record of a data table (REFERENCE §10).
//!
//! Conventions. A polygon is a list of vertices in counter-clockwise order and must be strictly
//! convex. A polyhedron's faces are vertex-index cycles, counter-clockwise seen from outside.
//! Coordinates λ of p satisfy Σ λ_i = 1 and Σ λ_i q_i = p; a point on the boundary gets the
//! coordinates of the boundary piece it lies on (an edge: linear; a vertex: its indicator), so no
//! formula ever divides by zero. "On the boundary" means within 1e-12 × the space's diameter.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

using Vec2 = Eigen::Vector2d;

// ---------------------------------------------------------------------------------------------
// Independent weights

//! Weights from text: "0.25,0.25,0.5" (one per object, by position) or "cube=0.25,G=0.5" (by
//! name; objects not named get 0). When `short_list_base` >= 0, a positional list may also have
//! N-1 values: they go to the objects other than that base, in order, and the base gets 0 (for
//! relative mode, where the base's weight is ignored). Any finite real is accepted (outside
//! [0, 1] extrapolates).
//! \throw InvalidInput on a bad number, an unknown or repeated name, a wrong count, a mix of
//! both forms.
[[nodiscard]] std::vector<double> parse_weights(std::string_view text, const std::vector<std::string>& names,
                                                int short_list_base = -1);

// ---------------------------------------------------------------------------------------------
// 2D: a point in a convex polygon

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

// ---------------------------------------------------------------------------------------------
// 3D: a point in a tetrahedron or a convex polyhedron

//! A convex polyhedron: vertices and polygonal faces (vertex cycles, counter-clockwise seen from
//! outside). Every vertex is a corner (no three collinear on an edge, no two faces coplanar).
struct ConvexPolyhedron {
  std::vector<Vec3> vertices;            //!< #n
  std::vector<std::vector<int>> faces;   //!< #F vertex cycles, CCW from outside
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
[[nodiscard]] std::vector<double> polyhedron_coordinates(const ConvexPolyhedron& polyhedron, const Vec3& p,
                                                         PolyhedronCoordinates kind = PolyhedronCoordinates::wachspress);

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

// ---------------------------------------------------------------------------------------------
// Data-driven weights (REFERENCE §10: one glyph per data record)

//! A table of text cells: a header line of column names, then records. Cells are parsed as
//! numbers only where used.
struct DataTable {
  std::string source;                              //!< file name, for messages
  std::vector<std::string> columns;                //!< header
  std::vector<std::vector<std::string>> records;   //!< #R records of #columns cells
};

//! Parses CSV (RFC 4180: comma separated, "quoted" cells with "" for a quote, LF or CRLF; blank
//! lines skipped). \throw IoError "<source>:<line>: <problem>" for an empty table, a record with
//! the wrong number of cells, an unterminated quote.
[[nodiscard]] DataTable parse_csv(std::string_view text, std::string_view source);
//! \throw IoError as parse_csv, or when the file cannot be read.
[[nodiscard]] DataTable read_csv(const std::filesystem::path& path);

struct DataWeightOptions {
  //! Min/max normalization per column over all records: w = (v − min)/(max − min), so the
  //! record with the column's smallest value gets 0 and the largest 1; a constant column gives 0.
  //! false: the raw values.
  bool normalize = true;
};

//! One weight per entry of `columns` for record `record` (0-based, the header is not a record).
//! An entry "-" stands for no column (weight 0, e.g. for the neutral base object).
//! \throw InvalidInput for an unknown column (message lists them), a record out of range, a
//! cell of a used column that is not a finite number (in any record, since min/max needs all).
[[nodiscard]] std::vector<double> record_weights(const DataTable& table, int record,
                                                 const std::vector<std::string>& columns,
                                                 const DataWeightOptions& options = {});

}  // namespace mm
