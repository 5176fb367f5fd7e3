#pragma once
// Small meshes made in code for the unit tests.
#include <string>
#include <vector>

#include "multimorph/compat/sphere_grid.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/shapes/shapes.h"

namespace mm::test {

//! The named built-in shapes at one resolution, in order.
inline std::vector<TriMesh> built_in_shapes(const std::vector<std::string>& names, int resolution) {
  std::vector<TriMesh> meshes;
  for (const auto& n : names) meshes.push_back(make_shape(n, {.resolution = resolution}));
  return meshes;
}

//! Icosahedron subdivided `levels` times, on the unit sphere, outward faces.
inline TriMesh icosphere(int levels) { return ico_grid(levels).mesh(); }

//! Regular octahedron, unit vertices, outward CCW faces.
inline TriMesh octahedron() {
  TriMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

//! Unit cube [0,1]^3, two triangles per face, outward CCW.
inline TriMesh cube() {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

//! A square torus (genus 1): an n x m grid wrapped both ways.
inline TriMesh grid_torus(int n = 8, int m = 6, double R = 2.0, double r = 0.5) {
  TriMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * 3.14159265358979323846 * i / n, v = 2 * 3.14159265358979323846 * j / m;
      t.positions.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

}  // namespace mm::test
