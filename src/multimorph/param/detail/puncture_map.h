#pragma once
//! The puncture maps of sphere_map (conformal, Tutte) and Möbius centering (not installed API). All
//! work on a compact mesh: every vertex is used, closed, manifold, genus 0, consistently oriented.
#include <string>
#include <vector>

#include "multimorph/core/progress.h"
#include "multimorph/core/topology.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/laplacian.h"

namespace mm::detail {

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

}  // namespace mm::detail
