#pragma once
//! Normals: per face, per vertex (angle-weighted) and per corner with a crease angle (REFERENCE §7).
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! #F unit face normals (right-hand rule); zero for degenerate faces.
[[nodiscard]] std::vector<Vec3> face_normals(const TriMesh& mesh);

//! #V unit vertex normals, incident face normals weighted by the corner angle (Thürmer–Wüthrich).
[[nodiscard]] std::vector<Vec3> vertex_normals(const TriMesh& mesh);

//! 3F corner normals (corner 3*f+k): corners of one vertex are grouped across the edges whose
//! dihedral angle is below `crease_angle_deg`; each group gets the angle-weighted mean normal of
//! its faces. Sharp edges stay sharp, smooth parts shade smoothly. O(F).
[[nodiscard]] std::vector<Vec3> corner_normals(const TriMesh& mesh, double crease_angle_deg = 30.0);

}  // namespace mm
