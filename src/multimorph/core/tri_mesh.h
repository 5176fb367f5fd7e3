#pragma once
//! The triangle mesh every stage of multimorph passes along.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <vector>

namespace mm {

using Vec3 = Eigen::Vector3d;
//! Vertex indices of one triangle, counter-clockwise seen from outside (outward normal by the
//! right-hand rule: n = (p1 - p0) x (p2 - p0)).
using Tri = std::array<int, 3>;

//! An indexed triangle mesh: double positions, int triangles. No invariants are enforced here;
//! validation (core/validate.h) says whether a mesh is closed, manifold, genus 0, ...
struct TriMesh {
  std::vector<Vec3> positions;  //!< #V vertex positions
  std::vector<Tri> triangles;   //!< #F triangles, counter-clockwise seen from outside

  [[nodiscard]] int num_vertices() const { return static_cast<int>(positions.size()); }
  [[nodiscard]] int num_faces() const { return static_cast<int>(triangles.size()); }
  [[nodiscard]] bool empty() const { return triangles.empty(); }
};

//! Axis-aligned bounding box of the positions (of all vertices, used or not).
struct BoundingBox {
  Vec3 min = Vec3::Constant(0.0);
  Vec3 max = Vec3::Constant(0.0);
  [[nodiscard]] double diagonal() const { return (max - min).norm(); }
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
};

//! Shapes whose bounding-box diagonals differ more than this many times: one frame (a blend, a
//! contact sheet) shows the smaller as a dot beside the larger (compat warns, a sheet frames each).
inline constexpr double kSizeRatioWarning = 3;

//! Bounding box of the finite positions; an all-zero box when there are none.
[[nodiscard]] BoundingBox bounding_box(const TriMesh& mesh);

//! Surface area (sum of triangle areas).
[[nodiscard]] double surface_area(const TriMesh& mesh);

//! Each vertex's share of the surface: a third of the area of every triangle around it.
[[nodiscard]] std::vector<double> vertex_areas(const TriMesh& mesh);

//! Barycentric coordinates of `point` (on or near face `face`, e.g. its closest point) with
//! respect to that face's corners, clamped to the triangle and summing to 1 (the centre for a
//! degenerate face).
[[nodiscard]] Vec3 face_barycentric(const TriMesh& mesh, int face, const Vec3& point);

//! Signed volume enclosed (divergence theorem); positive for a closed mesh with outward faces.
[[nodiscard]] double signed_volume(const TriMesh& mesh);

//! Drops vertices no triangle uses and renumbers the triangles. Returns the number removed.
int remove_unused_vertices(TriMesh& mesh);

//! Appends `other` to `mesh` (vertex indices of `other` shifted).
void append(TriMesh& mesh, const TriMesh& other);

}  // namespace mm
