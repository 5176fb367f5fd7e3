#pragma once
//! Correspondence for method A where registration matched an input to the reference (REFERENCE §12):
//! its remesh vertices moved onto the surface points matched to the reference's remesh vertices.
#include <vector>

#include "multimorph/compat/remesh.h"

namespace mm {

struct FollowReport {
  int matched = 0;  //!< vertices given a target: a matched point near the reference's vertex
  int reached = 0;  //!< of those, vertices moved all the way onto it
};

//! Two sphere maps agree only at their vertices, even where every vertex is matched: inside their
//! triangles they interpolate differently, and where a map wraps a thin part (a leg, a finger) onto
//! a small patch of sphere the difference is a large part of that part. So the correspondence of a
//! grid vertex is taken from the surfaces instead: the point of the input that registration placed
//! nearest the reference's remesh vertex (`placed`: the input's vertices on the reference's surface;
//! a match further than `max_distance` is none) is where the input's vertex should be. Normals are
//! not compared: that test refused 4-9 % of the camel's grid vertices, and the correspondence
//! benchmark is more accurate without it while the checks below keep the remesh as it was. Each
//! vertex moves towards it in this input's copy of the grid directions, all the way or as far as it
//! can (Gauss-Seidel rounds) without flipping a grid triangle (exact test: the grid stays a valid
//! spherical triangulation on a bijective map), making a remesh face degenerate, folding more of its
//! faces, taking its faces further from the surface than ¾ of `tolerance` or than they were, or
//! taking the remesh further from the input's own vertices under its faces than `tolerance` or than
//! it was (a tip narrower than a face, which the faces' sample points miss).
//! `pinned` vertices (the landmarks; empty: none) never move. The moves go in Gauss-Seidel rounds
//! until none moves, at most `rounds` (the decimated camel's copy moves for 31; the benchmark's
//! mean error at 10 rounds: 0.301 % there, 0.195 % over the one-surface copies, against 0.283 % and
//! 0.192 %, for 13 % more of the follow step's time). `stuck` (when given): per vertex, 1 where it
//! had a target and did not reach it.
FollowReport follow_reference(const MappedSurface& surface, const SphereLocator& locator,
                              const std::vector<Tri>& triangles, const std::vector<Vec3>& placed,
                              const std::vector<Vec3>& reference_positions, double max_distance, double tolerance,
                              std::vector<Vec3>& directions, std::vector<Vec3>& positions,
                              const std::vector<char>& pinned = {}, std::vector<char>* stuck = nullptr,
                              int rounds = 50);

//! Tangential relaxation of a remesh on its own surface: `rounds` times, every vertex moves towards
//! the surface point nearest the centroid of its neighbours (none further than `max_distance`), in
//! one round of follow_reference (the centroids move with it), so that the remesh keeps to the
//! surface, its grid stays valid and no face folds. A sphere map stretches the grid's triangles into
//! needles on the surface where it is far from conformal (a limb squeezed on the sphere); the remesh
//! that registered inputs copy (remesh_method) is relaxed first, since a needle's corners copied
//! with the correspondence's noise across its width turn it over, which blocks those corners from
//! following. `pinned` vertices (a crease's, the landmarks'; empty: none) never move.
void relax_remesh(const MappedSurface& surface, const SphereLocator& locator, const std::vector<Tri>& triangles,
                  int rounds, double max_distance, double tolerance, std::vector<Vec3>& directions,
                  std::vector<Vec3>& positions, const std::vector<char>& pinned = {});

}  // namespace mm
