#pragma once
//! Method B (REFERENCE §3): the supermesh of N sphere maps — the arrangement of all their edges
//! (great arcs). Its vertices are every vertex of every map and every crossing of two edges of
//! different maps; its faces are the cells of the arrangement (convex spherical polygons),
//! triangulated. Every vertex gets a position on each input's surface, so the result reproduces
//! every input exactly, sharp edges included.
//!
//! Robustness: every topological decision is an exact sign test, and degenerate configurations
//! (a vertex of one map on an arc of another, coincident vertices, shared arcs, three arcs through
//! one point) are resolved by symbolic perturbation — map k is taken as rotated by the
//! infinitesimal angle k·eps about one fixed generic axis — so the arrangement is always a valid
//! subdivision: closed, manifold, genus 0, no holes, no T-junctions. Exactly coincident inputs give
//! zero-area cells there.
//!
//! Schedules. `direct` computes the crossings of every pair of maps and sorts each edge's
//! crossings at once. `pairwise` is the thesis's schedule — log2 n passes, neighbouring groups
//! merged in each, an odd group carried to the next pass (the thesis left it out) — but it keeps
//! the cells polygonal between passes: the thesis triangulated every intermediate supermesh, and
//! the next pass's arcs then crossed those diagonals, adding vertices that no input asks for. So
//! both schedules build the same arrangement; they differ in the order the crossings along an edge
//! are merged (a check of the predicates' consistency) and in what they can report per pass.
#include <span>
#include <string>
#include <vector>

#include "multimorph/core/errors.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

//! A sphere map that carries one or more shapes with its connectivity (an input mesh, or an
//! earlier supermesh carrying the shapes merged so far).
struct MappedShapes {
  std::vector<Tri> triangles;             //!< CCW seen from outside; det[a,b,c] > 0 on the sphere
  std::vector<Vec3> directions;           //!< #V points on the unit sphere (the map)
  std::vector<std::vector<Vec3>> shapes;  //!< each #V positions with these triangles
};

enum class OverlaySchedule { direct, pairwise };

//! The most vertices a supermesh may have unless the caller raises it: each vertex carries all N
//! inputs' positions, and while it is built the arrangement holds about 100 bytes per crossing,
//! so 20 million vertices of 4 inputs take about 4 GB.
inline constexpr double kMaxSupermeshVertices = 2e7;

//! Crossings of two maps of n_a and n_b vertices are about c·sqrt(n_a·n_b), c = 6–8 measured on
//! built-in and CGAL shapes; c = 2 is a floor that no pair measured came near.
inline constexpr double kCrossingsFloorFactor = 2.0;

//! A lower estimate of the vertices of the supermesh of maps with these vertex counts: the maps'
//! vertices and kCrossingsFloorFactor·sqrt(n_i·n_j) crossings per pair.
[[nodiscard]] double supermesh_vertices_floor(const std::vector<int>& map_vertices);
//! \throw InvalidInput "the supermesh would have at least about N vertices, more than the limit
//! of M" when supermesh_vertices_floor(map_vertices) > max_vertices.
void require_supermesh_within(const std::vector<int>& map_vertices, double max_vertices);
//! \throw InvalidInput "the supermesh would have [at least about] N vertices, more than the limit
//! of M" when vertices > max_vertices (`estimate`: N is a floor).
void require_supermesh_vertices(double vertices, double max_vertices, bool estimate = false);

//! One pass of the pairwise schedule (direct: one pass merging everything).
struct OverlayPass {
  int merges = 0;
  std::vector<int> vertices;  //!< vertex count of each supermesh (group arrangement) the pass made
  int crossings = 0;          //!< new crossing vertices, all merges
  double seconds = 0;
};

struct OverlayStats {
  int crossings = 0;         //!< edge x edge crossings of different maps (new vertices)
  int degenerate_tests = 0;  //!< sign tests that needed the perturbation (exact zeros)
  std::vector<OverlayPass> passes;
};

//! A failure while crossing two maps (one of them is not a valid spherical triangulation): says
//! which two, so that a caller can name its inputs.
class OverlayPairError : public SolverError {
 public:
  OverlayPairError(int first, int second, const std::string& what) : SolverError(what), first(first), second(second) {}
  int first, second;  //!< the two maps' indices
};

//! The supermesh of `maps`: its triangles and directions, and shapes = every map's shapes in map
//! order, each sampled at every supermesh vertex by barycentric interpolation in the triangle of
//! that map which contains it (exact on the map's own edges and vertices).
//! \pre at least one map; every map bijective (every triangle positively oriented on the sphere).
//! \throw SolverError if a map is not a valid spherical triangulation (OverlayPairError when the
//! crossing of two maps finds it); InvalidInput "the supermesh would have N vertices, more than the
//! limit of M" as require_supermesh_within, or when the exact count exceeds `max_vertices` once the
//! crossings are known (before the supermesh is built).
[[nodiscard]] MappedShapes overlay(std::span<const MappedShapes> maps,
                                   OverlaySchedule schedule = OverlaySchedule::direct, OverlayStats* stats = nullptr,
                                   double max_vertices = kMaxSupermeshVertices);

//! Two maps (a is map 0, b map 1).
[[nodiscard]] MappedShapes overlay(const MappedShapes& a, const MappedShapes& b, OverlayStats* stats = nullptr);

}  // namespace mm
