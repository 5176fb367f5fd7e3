#pragma once
//! Sample grids on the unit sphere for compatible remeshing (REFERENCE §2 step 2). Every grid is a
//! closed genus-0 triangulation whose triangles have det[a,b,c] > 0 (counter-clockwise seen from
//! outside).
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct SphereGrid {
  std::string name;              //!< the spec it was made from, e.g. "ico:5"
  std::vector<Vec3> directions;  //!< #V unit vectors
  std::vector<Tri> triangles;    //!< #F, det[a,b,c] > 0

  [[nodiscard]] TriMesh mesh() const { return {directions, triangles}; }
};

//! The most vertices a grid may have (ico:11 has 41,943,042): beyond it one grid's arrays alone,
//! per input, outgrow this machine's memory.
inline constexpr double kMaxGridVertices = 5e7;

//! A parsed grid name: `uv:NxM`, `ico:L`, `octa:N`, `adaptive:EPS[,max=V]`.
struct GridSpec {
  enum class Kind { UV, Ico, Octa, Adaptive } kind = Kind::Ico;
  int meridians = 0, parallels = 0;  //!< uv
  int level = 0;                     //!< ico
  int size = 0;                      //!< octa
  double epsilon = 0.0;              //!< adaptive: tolerance x bounding-box diagonal
  int max_vertices = 200000;         //!< adaptive: stop refining here
  int start_level = 3;               //!< adaptive: the icosphere it refines
  std::string name;                  //!< as given
};

//! \throw InvalidInput with the accepted forms when `text` is not a grid name, or one of more than
//! kMaxGridVertices vertices.
[[nodiscard]] GridSpec parse_grid_spec(std::string_view text);

//! The thesis's UV sphere: N meridians x M parallels (latitudes uniform in angle, poles excluded)
//! plus the two poles, joined by triangle fans: N*M + 2 vertices, 2*N*M faces, no degenerate
//! triangle at the poles. \pre N >= 3, M >= 1.
[[nodiscard]] SphereGrid uv_grid(int meridians, int parallels);

//! Icosahedron, each triangle split into 4 `level` times, projected: 10*4^L + 2 vertices.
[[nodiscard]] SphereGrid ico_grid(int level);

//! Praun & Hoppe's octahedral image: the (N+1)x(N+1) samples of the square [-1,1]^2 unfolded onto
//! the octahedron |x|+|y|+|z| = 1 (boundary folded at the side midpoints, corners at the south
//! pole), projected: N^2 + 2 vertices, 2N^2 faces. Cells are split along the octahedron's edges so
//! that each triangle lies in one octahedron face. \pre N even, N >= 2.
[[nodiscard]] SphereGrid octa_grid(int n);

//! Makes each of `points` (distinct unit vectors: the landmarks' common directions) a vertex of
//! `grid`, so that every remesh on it has a vertex exactly there: the nearest corner of the triangle
//! that holds the point is moved onto it when that keeps its triangles positive (exact test) and no
//! earlier point took it; otherwise the triangle is split at the point (or, on an edge, the edge and
//! its two triangles). Returns the vertex of each point. \throw InvalidInput for repeated points.
[[nodiscard]] std::vector<int> place_grid_vertices(SphereGrid& grid, const std::vector<Vec3>& points);

//! The grid of a non-adaptive spec. \throw InvalidInput for an adaptive spec (adaptive_grid.h builds those).
[[nodiscard]] SphereGrid make_grid(const GridSpec& spec);

}  // namespace mm
