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
  const std::set<std::string> given(names.begin(), names.end());
  std::set<std::string> used;
  std::map<std::string, int> next;  // the next number to try, per name
  std::vector<std::string> out;
  for (std::string name : names) {
    if (name.empty()) name = "object";
    if (used.insert(name).second) {
      out.push_back(name);
      continue;
    }
    int& k = next.try_emplace(name, 2).first->second;
    std::string unique;
    do unique = name + "-" + std::to_string(k++);
    while (given.count(unique) || used.count(unique));
    used.insert(unique);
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
