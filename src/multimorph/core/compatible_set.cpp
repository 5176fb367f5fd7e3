#include "multimorph/core/compatible_set.h"

#include <map>
#include <set>

#include "multimorph/core/errors.h"

namespace mm {

int CompatibleSet::index_of(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("no object named '" + name + "' in the set (objects: " + known + ")");
}

std::vector<std::string> unique_names(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  std::set<std::string> taken(names.begin(), names.end());
  std::map<std::string, int> seen;
  for (std::string name : names) {
    if (name.empty()) name = "object";
    if (seen[name]++ == 0) {
      out.push_back(name);
      continue;
    }
    std::string unique;
    do unique = name + "-" + std::to_string(seen[name]++);
    while (taken.count(unique));
    taken.insert(unique);
    out.push_back(unique);
  }
  return out;
}

CompatibleSet make_compatible_set(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names) {
  if (meshes.size() != names.size()) throw InvalidInput("make_compatible_set: one name per mesh is needed");
  if (meshes.empty()) throw InvalidInput("a compatible set needs at least one mesh");
  CompatibleSet set;
  set.names = names;
  set.triangles = meshes[0].triangles;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const TriMesh& m = meshes[i];
    if (m.num_vertices() != meshes[0].num_vertices())
      throw InvalidInput(names[i] + ": not compatible with " + names[0] + ": " + std::to_string(m.num_vertices()) +
                         " vertices instead of " + std::to_string(meshes[0].num_vertices()));
    if (m.triangles != meshes[0].triangles) {
      if (m.num_faces() != meshes[0].num_faces())
        throw InvalidInput(names[i] + ": not compatible with " + names[0] + ": " + std::to_string(m.num_faces()) +
                           " faces instead of " + std::to_string(meshes[0].num_faces()));
      size_t f = 0;
      while (m.triangles[f] == meshes[0].triangles[f]) ++f;
      throw InvalidInput(names[i] + ": not compatible with " + names[0] + ": face " + std::to_string(f) +
                         " differs (different connectivity)");
    }
    set.shapes.push_back(m.positions);
  }
  return set;
}

}  // namespace mm
