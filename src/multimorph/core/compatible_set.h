#pragma once
//! N meshes with one connectivity and vertex-to-vertex correspondence: what `compat` produces
//! and `blend` / `anim` consume.
#include <string>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct CompatibleSet {
  std::vector<std::string> names;        //!< #N object names (input file stems)
  std::vector<Tri> triangles;            //!< #F shared triangles, CCW seen from outside
  std::vector<std::vector<Vec3>> shapes; //!< #N × #V positions; vertex i corresponds across shapes

  [[nodiscard]] int num_objects() const { return static_cast<int>(shapes.size()); }
  [[nodiscard]] int num_vertices() const { return shapes.empty() ? 0 : static_cast<int>(shapes[0].size()); }
  //! Object i as a standalone mesh.
  [[nodiscard]] TriMesh mesh(int i) const { return {shapes.at(i), triangles}; }
  //! Index of the object with this name. \throw InvalidInput when there is none (message lists the names).
  [[nodiscard]] int index_of(const std::string& name) const;
};

//! `names` with repeats made unique: the second "cube" becomes "cube-2", the third "cube-3" (skipping
//! a name already given); an empty name becomes "object". The one rule every command names objects by.
[[nodiscard]] std::vector<std::string> unique_names(const std::vector<std::string>& names);

//! \throw InvalidInput when the meshes are not compatible: names the first mismatching one and
//! why (vertex count, face list). `names` labels the meshes in messages and in the result.
[[nodiscard]] CompatibleSet make_compatible_set(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names);

}  // namespace mm
