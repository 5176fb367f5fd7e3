#pragma once
//! Vertex welding: STL files, and OBJ files with split normals or UVs, arrive with one vertex per
//! corner; a morphing pipeline needs the welded surface.
#include "multimorph/core/tri_mesh.h"

namespace mm {

struct WeldResult {
  int merged_vertices = 0;  //!< vertices merged into another one
  int dropped_faces = 0;    //!< faces that lost a corner to the merge (two equal indices)
};

//! Merges vertices closer than `relative_tolerance` x bounding-box diagonal (0: exactly equal
//! positions). Each cluster keeps its first vertex; the others are removed and vertex order is
//! kept. Faces that collapse are dropped. Clusters are transitive (single linkage).
//! Runs in O(V) expected time (hash grid). Non-finite positions are never merged.
WeldResult weld_vertices(TriMesh& mesh, double relative_tolerance = 0.0);

}  // namespace mm
