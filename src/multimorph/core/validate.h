#pragma once
//! Validation: what a mesh is (closed, manifold, genus, ...) and whether it can be morphed.
#include <string>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

//! Everything `multimorph info` reports about one mesh.
struct MeshReport {
  int num_vertices = 0;
  int num_faces = 0;
  int num_edges = 0;
  int invalid_faces = 0;       //!< faces with a vertex index outside [0, #V)
  int nonfinite_vertices = 0;  //!< NaN or infinite coordinates
  int unused_vertices = 0;
  int degenerate_faces = 0;    //!< repeated vertex, or collinear: |e1 x e2| <= 1e-12 * longest edge^2
  int duplicate_faces = 0;     //!< same three vertices as an earlier face, in any order
  int boundary_edges = 0;
  int boundary_loops = 0;
  int nonmanifold_edges = 0;     //!< edges with three or more faces
  int nonmanifold_vertices = 0;  //!< vertices whose faces form more than one fan
  int components = 0;
  bool consistently_oriented = true;  //!< every interior edge is crossed in opposite directions
  bool orientable = true;             //!< some choice of face orientations is consistent
  int euler_characteristic = 0;       //!< V - E + F over used vertices
  int genus = -1;                     //!< sum over components; -1 when undefined (non-manifold / non-orientable)
  BoundingBox box;
  double area = 0.0;
  double volume = 0.0;  //!< signed; negative when a closed mesh's faces point inward

  [[nodiscard]] bool closed() const { return boundary_edges == 0; }
  [[nodiscard]] bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices == 0; }
  //! Closed, manifold, one component, orientable, genus 0, finite, non-empty: what a sphere map needs.
  [[nodiscard]] bool morphable() const;
  //! Why the mesh cannot be morphed, most fundamental first ("genus 1: a spherical map needs genus 0").
  //! Empty when morphable().
  [[nodiscard]] std::vector<std::string> blockers() const;
  //! Fixable or harmless findings (unused vertices, degenerate faces, inward faces).
  [[nodiscard]] std::vector<std::string> warnings() const;
};

[[nodiscard]] MeshReport analyze(const TriMesh& mesh);

//! \throw TopologyError "<name>: <first blocker>" unless analyze(mesh).morphable(); for a mesh
//! that welding would make usable (a triangle soup), the message says so and names --weld.
void require_morphable(const TriMesh& mesh, const std::string& name);

//! What every input to be morphed goes through (make_compatible, the tool's param): faces pointing
//! inward or inconsistently are flipped outward — an inward-facing input would get a mirror-image
//! sphere map, which no rotation undoes — then require_morphable. Returns whether faces were flipped.
bool prepare_morph_input(TriMesh& mesh, const std::string& name);

//! Flips faces so that every component is consistently oriented, and closed components have
//! outward normals (positive volume). Returns false (mesh unchanged) when a component is
//! non-orientable or non-manifold.
bool orient_outward(TriMesh& mesh);

}  // namespace mm
