#pragma once
//! Mesh generators behind the built-in shapes (internal to shapes/): rings stitched into a tube
//! (surfaces of revolution, swept tubes), a union of axis-aligned boxes, the extrusion of a
//! planar triangulation, and subdivided polyhedra. Each returns a closed mesh whose faces are
//! counter-clockwise seen from outside, by construction (no orientation fix-up afterwards).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <tuple>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

using Vec2 = Eigen::Vector2d;

//! Segments for a circle of `radius` with edges about `edge` long: max(3, round(2 pi r / edge)).
[[nodiscard]] int ring_segments(double radius, double edge);

//! One circle of vertices: center + radius (cos t u + sin t v), t = phase + 2 pi j / segments.
//! u, v are orthonormal and u x v points the way the stack of rings advances.
struct Ring {
  Vec3 center;
  Vec3 u;
  Vec3 v;
  double radius = 0.0;
  int segments = 3;
  double phase = 0.0;  //!< in [0, 2 pi / segments): staggering neighbours makes better triangles
};

//! A closed tube: a pole, rings, a pole. Neighbouring rings may have different segment counts;
//! they are zipped by angle (n0 + n1 triangles), the poles are triangle fans. Outward means to the
//! right of the (radius, advance) profile: for rings advancing with growing then shrinking radius
//! the surface encloses the rings' axis.
//! \pre at least one ring; every radius > 0.
[[nodiscard]] TriMesh stitch_rings(const Vec3& first_pole, const std::vector<Ring>& rings,
                                   const Vec3& last_pole);

//! A profile in the (r, y) half-plane r >= 0 for a surface of revolution about the y axis: a
//! chain of smooth pieces, each a curve over t in [0, 1]; a piece starts where the last one ended,
//! and the joints stay vertices (creases).
class Profile {
 public:
  explicit Profile(Vec2 start) : end_(start), start_(start) {}
  Profile& line_to(const Vec2& p);
  //! Circular arc about `center` from the current point's angle to `end_angle` (radians; the
  //! sign of the difference gives the direction).
  Profile& arc_to(const Vec2& center, double end_angle);
  //! Quadratic Bezier with one control point.
  Profile& bezier_to(const Vec2& control, const Vec2& p);
  //! Catmull-Rom spline through `points` (the last is the new end). An end on the axis gets a
  //! tangent perpendicular to the axis, so the revolved surface is smooth at its pole.
  Profile& spline_through(const std::vector<Vec2>& points);
  //! Any parametric piece; curve(0) must be the current end.
  Profile& curve(std::function<Vec2(double)> curve);

  //! Points about `edge` apart along each piece (each piece at least one segment), joints kept.
  [[nodiscard]] std::vector<Vec2> sample(double edge) const;

 private:
  std::vector<std::function<Vec2(double)>> pieces_;
  Vec2 end_;
  Vec2 start_;
};

//! Surface of revolution about +y of a profile (r, y) whose first and last points lie on the axis
//! (r = 0) and whose other points have r > 0. Rings are about `edge` apart and their edges about
//! `edge` long, so triangles are near-equilateral everywhere, poles included. Outward is to the
//! right of the profile's direction (up the outside: first point at the bottom).
[[nodiscard]] TriMesh revolve(const Profile& profile, double edge);

//! A tube of `radius` along the curve c(t), t in [0, 1], with hemispherical caps; `segments`
//! around, rings about as far apart as the edges around (rotation-minimizing frames).
//! \pre the curve's radius of curvature stays above `radius` and the tube misses itself.
[[nodiscard]] TriMesh capped_tube(const std::function<Vec3(double)>& curve, double radius, int segments);

//! An axis-aligned box [lo, hi].
struct Box {
  Vec3 lo;
  Vec3 hi;
};

//! The boundary of the union of boxes on a rectilinear grid through every box's faces, each
//! interval cut into cells about `edge` wide; every boundary cell face is a quad split in two.
//! \pre the union is connected through faces and no two of its grid cells meet only at an
//! edge or a corner (else the boundary is non-manifold there).
[[nodiscard]] TriMesh box_union(const std::vector<Box>& boxes, double edge);

//! A triangulated planar region (counter-clockwise triangles in the xy plane) whose boundary is
//! one loop.
struct PlanarMesh {
  std::vector<Vec2> points;
  std::vector<Tri> triangles;
};

//! The prism over `region`: z from -depth/2 to depth/2, `layers` rows of quads on the sides.
[[nodiscard]] TriMesh extrude(const PlanarMesh& region, double depth, int layers);

//! Builds a polyhedron face by face from shared corners; edges are cut into segments whose
//! vertices neighbouring faces share, so the result is watertight.
class PolyhedronBuilder {
 public:
  explicit PolyhedronBuilder(std::vector<Vec3> corners);
  //! Triangle a, b, c (counter-clockwise seen from outside), each edge cut into `frequency`.
  void add_triangle(int a, int b, int c, int frequency);
  //! Quad a, b, c, d (counter-clockwise), a-b and d-c cut into nu, a-d and b-c into nv.
  void add_quad(int a, int b, int c, int d, int nu, int nv);
  [[nodiscard]] TriMesh take() { return std::move(mesh_); }

 private:
  int edge_vertex(int a, int b, int i, int n);
  int new_vertex(const Vec3& p);
  void add_cell(int a, int b, int c, int d);  // counter-clockwise quad, split along its shorter diagonal

  TriMesh mesh_;
  std::map<std::tuple<int, int, int, int>, int> edge_vertices_;  // (a < b, n, i) -> vertex
};

}  // namespace mm
