#pragma once
//! Method B (REFERENCE §3): the supermesh of two sphere maps. Its vertices are every vertex of A,
//! every vertex of B and every crossing of an A edge with a B edge (great arcs); its faces are the
//! cells of the overlay (convex spherical polygons), triangulated. Every vertex gets a position on
//! each input's surface, so the result reproduces A and B exactly, sharp edges included.
//!
//! Robustness: every topological decision is an orientation test decided exactly, and degenerate
//! configurations (a vertex of one map on an arc of the other, coincident vertices, shared arcs)
//! are resolved by symbolic perturbation — B's map is taken as rotated by an infinitesimal angle
//! about a fixed generic axis — so the overlay is always a valid subdivision: closed, manifold,
//! genus 0, no holes, no T-junctions. Exactly coincident inputs give zero-area cells there.
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! A sphere map that carries one or more shapes with its connectivity (an input mesh, or an
//! earlier supermesh carrying the shapes merged so far).
struct MappedShapes {
  std::vector<Tri> triangles;               //!< CCW seen from outside; det[a,b,c] > 0 on the sphere
  std::vector<Vec3> directions;             //!< #V points on the unit sphere (the map)
  std::vector<std::vector<Vec3>> shapes;    //!< each #V positions with these triangles
};

struct OverlayStats {
  int crossings = 0;        //!< A edge x B edge crossings (new vertices)
  int degenerate_tests = 0; //!< orientation tests that needed the perturbation (exact zeros)
};

//! The supermesh of `a` and `b`: its triangles and directions, and shapes = a.shapes followed by
//! b.shapes, each sampled at every supermesh vertex by barycentric interpolation in the triangle
//! of that map which contains it (exact on the map's own edges and vertices).
//! \pre both maps bijective (every triangle positively oriented on the sphere).
//! \throw SolverError if a map is not a valid spherical triangulation.
[[nodiscard]] MappedShapes overlay(const MappedShapes& a, const MappedShapes& b, OverlayStats* stats = nullptr);

}  // namespace mm
