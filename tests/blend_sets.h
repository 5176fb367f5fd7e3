#pragma once
// Compatible sets for the blend tests: one torus and copies of it with their vertices moved.
#include <random>
#include <string>
#include <vector>

#include "multimorph/core/compatible_set.h"
#include "test_meshes.h"

namespace mm::test {

// A compatible set made trivially: one mesh, the others its vertices moved.
inline CompatibleSet make_set(int objects, int n = 40, int m = 30, unsigned seed = 1) {
  const TriMesh base = test::grid_torus(n, m);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.2);
  std::vector<TriMesh> meshes;
  std::vector<std::string> names;
  for (int i = 0; i < objects; ++i) {
    TriMesh t = base;
    if (i > 0)
      for (Vec3& p : t.positions) p += Vec3(g(rng), g(rng), g(rng));
    meshes.push_back(t);
    names.push_back("obj" + std::to_string(i));
  }
  return make_compatible_set(meshes, names);
}

// Object `i` moves only the vertices with index < count.
inline void make_local(CompatibleSet& set, int i, int count) {
  for (int v = count; v < set.num_vertices(); ++v) set.shapes[i][v] = set.shapes[0][v];
}

inline double diag(const CompatibleSet& set) { return bounding_box(set.mesh(0)).diagonal(); }

}  // namespace mm::test
