#pragma once
//! Normals: per face, per vertex (angle-weighted) and per corner with a crease angle (REFERENCE §7).
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! #F unit face normals (right-hand rule); zero for degenerate faces.
[[nodiscard]] std::vector<Vec3> face_normals(const TriMesh& mesh);

//! #V unit vertex normals, incident face normals weighted by the corner angle (Thürmer–Wüthrich).
[[nodiscard]] std::vector<Vec3> vertex_normals(const TriMesh& mesh);

//! 3F corner normals (corner 3*f+k): corners of one vertex are grouped across the edges with
//! exactly two faces whose dihedral angle is below `crease_angle_deg`; each group gets the
//! angle-weighted mean normal of its faces (a corner whose group sums to zero: its face's normal).
//! Sharp edges stay sharp, smooth parts shade smoothly. O(F), parallel over vertices.
//! \throw TopologyError for a vertex index out of range.
[[nodiscard]] std::vector<Vec3> corner_normals(const TriMesh& mesh, double crease_angle_deg = 30.0);

//! The same normals indexed: corner_normals(mesh, a)[c] == normals[corner_group[c]]. About one
//! normal per vertex on smooth parts instead of one per corner (what a renderer or an OBJ keeps).
struct CornerNormalGroups {
  std::vector<int> corner_group;  //!< 3F: group of corner 3f+k
  std::vector<Vec3> normals;      //!< #G, numbered by vertex, then by the vertex's first corner
};
//! \throw TopologyError for a vertex index out of range.
[[nodiscard]] CornerNormalGroups corner_normal_groups(const TriMesh& mesh, double crease_angle_deg = 30.0);

}  // namespace mm
