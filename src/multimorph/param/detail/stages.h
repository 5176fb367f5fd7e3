#pragma once
//! Internal stages of sphere_map (not installed API). All work on a compact mesh: every vertex
//! is used, closed, manifold, genus 0, consistently oriented.
#include <string>
#include <vector>

#include "multimorph/core/progress.h"
#include "multimorph/core/topology.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/laplacian.h"

namespace mm::detail {

// ---- puncture_map.cpp ----------------------------------------------------------------------

enum class PlanarWeights { Uniform, Cotangent };

struct PunctureResult {
  std::vector<Vec3> directions;  //!< #V
  int puncture = -1;             //!< the vertex sent to the north pole
  double scale = 1.0;            //!< plane scale before inverse stereographic projection
  int clamped_weights = 0;       //!< negative / tiny cotangent weights raised
};

//! Vertex whose star is best shaped (largest smallest angle, no angle over 40% of its total).
[[nodiscard]] int choose_puncture_vertex(const TriMesh& mesh, const MeshTopology& topo);

//! Removes `puncture`'s star, puts its link on a convex polygon (regular for Uniform; spaced by the
//! star's angles for Cotangent), solves the Dirichlet problem with positive weights (a planar
//! embedding by Tutte/Floater), and lifts it by inverse stereographic projection at a scale where
//! every chord triangle is positive in exact arithmetic (s²(r² − |c|²) < 1 per circumcircle).
//! `solver` keeps the symbolic analysis between calls with one connectivity and puncture.
[[nodiscard]] PunctureResult puncture_map(const TriMesh& mesh, const MeshTopology& topo, PlanarWeights weights,
                                          int puncture, SparseCholesky& solver);

//! Choi, Lam & Lui's second step (2015): after a puncture map that sent its vertex to the north
//! pole, re-solve the northern half harmonically (cotangent weights) in the plane projected from
//! the south pole, the southern half fixed, which removes the distortion the puncture left around
//! that vertex. Kept only when it adds no flipped triangle; returns the vertices re-solved (0: none).
int conformal_fixup(const TriMesh& mesh, const MeshTopology& topo, std::vector<Vec3>& u);

//! Per-face surface areas, normalized to sum 1.
[[nodiscard]] std::vector<double> face_area_weights(const TriMesh& mesh);

//! Möbius centering (Baden, Crane & Kazhdan 2018): Newton steps on the hyperbolic translation that
//! puts the mapped surface's centroid Σ_f w_f ĉ_f (ĉ_f: the normalized centroid of face f's
//! directions, w_f: face_area_weights) at the origin. A step that would add flipped triangles (exact check) is halved.
//! Returns the iterations taken.
int mobius_center(const std::vector<Tri>& triangles, const std::vector<double>& weights, std::vector<Vec3>& u,
                  int max_iterations = 40);

// ---- progressive.cpp -------------------------------------------------------------------------

//! One half-edge collapse u -> v; the two faces on edge uv die, u's other faces get v.
struct CollapseRecord {
  int u = -1, v = -1;
  int dead[2] = {-1, -1};
  int moved_begin = 0, moved_end = 0;  //!< range in CollapseHierarchy::moved_faces
};

//! A sequence of collapses from the full mesh down to a tetrahedron. Depends only on connectivity
//! for validity (the order was chosen from one geometry), so it can be reused for other positions.
struct CollapseHierarchy {
  std::vector<CollapseRecord> records;  //!< in collapse order
  std::vector<int> moved_faces;
  std::vector<Tri> base_triangles;      //!< every face as it reads at the base (dead faces as they died)
  std::vector<char> base_alive;         //!< #F: alive at the base (4 faces)
  int num_vertices = 0;
  int relaxed_from = -1;                //!< first record collapsed without the quality conditions

  [[nodiscard]] static CollapseHierarchy build(const TriMesh& mesh);
};

enum class StretchKind { AreaAndAngle, SymmetricDirichlet };

struct StretchOptions {
  StretchKind kind = StretchKind::AreaAndAngle;
  double angle_weight = 0.1;
  int max_iterations = 40;
  double tolerance = 3e-3;
  ProgressCallback progress;
  //! Keeps the analysis of the full-resolution system between calls (may be null).
  SparseCholesky* final_solver = nullptr;
};

struct StretchStats {
  int iterations = 0;          //!< final-resolution iterations (global step + local sweep)
  double energy = 0;           //!< final energy / its lower bound
  int retried_splits = 0;      //!< vertex split placement directions that failed
  int repaired_splits = 0;     //!< neighbourhood repairs before a split could be placed
  double split_seconds = 0;    //!< undoing collapses and placing the vertices
  double level_seconds = 0;    //!< optimization at intermediate levels
  double final_seconds = 0;    //!< optimization at full resolution
};

//! Coarse-to-fine embedding along `hierarchy` (vertex splits in reverse collapse order), minimizing
//! the stretch energy at every level. Bijective by construction: every position change is checked
//! with the exact orientation predicate. \throw SolverError when a split cannot be placed.
[[nodiscard]] std::vector<Vec3> progressive_embedding(const TriMesh& mesh, const CollapseHierarchy& hierarchy,
                                                      const StretchOptions& options, StretchStats& stats);

//! Flip-free sweeps of the stretch energy from a bijective map of the full mesh.
StretchStats optimize_stretch(const TriMesh& mesh, std::vector<Vec3>& u, const StretchOptions& options);

}  // namespace mm::detail
