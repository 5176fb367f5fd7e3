#pragma once
//! Internal helpers of the per-input moves of a remesh's vertices (repair_folds, snap_to_creases):
//! a vertex moves on the sphere, in that input's copy of the grid directions, and is sampled on the
//! surface again. Not installed API.
#include <vector>

#include "multimorph/compat/point_location.h"
#include "multimorph/core/tri_mesh.h"

namespace mm::detail {

//! The point of `mesh` at direction `d` of its map (what sample_surface computes for many).
[[nodiscard]] Vec3 surface_point(const TriMesh& mesh, const SphereLocator& locator, const Vec3& d);

//! The faces at each vertex.
[[nodiscard]] std::vector<std::vector<int>> faces_at_vertices(const std::vector<Tri>& triangles, int num_vertices);

//! The vertices split into sets in which no two share a face (a greedy colouring in index order):
//! moves of one set's vertices touch disjoint rings, so they can run in parallel and the result does
//! not depend on the threads. `faces_of`: faces_at_vertices.
[[nodiscard]] std::vector<std::vector<int>> independent_sets(const std::vector<Tri>& triangles,
                                                             const std::vector<std::vector<int>>& faces_of);

//! How far the faces around vertex v (`faces`) are from the surface, measured at each face's centre
//! and at the midpoint of each edge at v, against the surface point of the same direction.
[[nodiscard]] double ring_deviation(const TriMesh& mesh, const SphereLocator& locator,
                                    const std::vector<Tri>& triangles, const std::vector<int>& faces, int v,
                                    const std::vector<Vec3>& directions, const std::vector<Vec3>& positions);

//! ring_deviation at three more points of each face around v, barycentric (½, ¼, ¼) and its turns:
//! between the centre and the corners, where many small moves can take a face off the surface
//! while the centre and the edge midpoints stay close.
[[nodiscard]] double ring_inner_deviation(const TriMesh& mesh, const SphereLocator& locator,
                                          const std::vector<Tri>& triangles, const std::vector<int>& faces,
                                          const std::vector<Vec3>& directions, const std::vector<Vec3>& positions);

//! Whether the faces around a vertex are all positive on the sphere (exact test).
[[nodiscard]] bool ring_positive(const std::vector<Tri>& triangles, const std::vector<int>& faces,
                                 const std::vector<Vec3>& directions);

//! Whether no face around a vertex is a needle or a cap in `positions` (area below 1e-6 of its
//! longest edge squared): a move must not make one, or the remesh would have a degenerate face.
[[nodiscard]] bool ring_nondegenerate(const std::vector<Tri>& triangles, const std::vector<int>& faces,
                                      const std::vector<Vec3>& positions);

//! normal_agreement of one face with corners (a, b, c) over a surface face of unit normal n.
double agreement_of(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n);

//! normal_agreement of grid face f as it stands: its corners' positions against the input face
//! under the centre of its corners' directions (`input_normals`: the input's face_normals).
[[nodiscard]] double face_agreement(const SphereLocator& locator, const std::vector<Vec3>& input_normals,
                                    const std::vector<Tri>& triangles, int f, const std::vector<Vec3>& directions,
                                    const std::vector<Vec3>& positions);

}  // namespace mm::detail
