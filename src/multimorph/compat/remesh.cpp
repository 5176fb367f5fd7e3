#include "multimorph/compat/remesh.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "multimorph/compat/detail/remesh_ring.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/topology.h"

namespace mm {

namespace {

// The surface point at a located direction: the face's corners with the same barycentric coordinates.
Vec3 interpolate(const TriMesh& mesh, const SphereLocation& l) {
  const Tri& t = mesh.triangles[l.face];
  return l.bary[0] * mesh.positions[t[0]] + l.bary[1] * mesh.positions[t[1]] + l.bary[2] * mesh.positions[t[2]];
}

}  // namespace

std::vector<Vec3> sample_surface(const MappedSurface& surface, const SphereLocator& locator,
                                 const std::vector<Vec3>& directions) {
  const auto locations = locator.locate(directions);
  std::vector<Vec3> points(directions.size());
  tbb::parallel_for(size_t{0}, directions.size(),
                    [&](size_t i) { points[i] = interpolate(*surface.mesh, locations[i]); });
  return points;
}

namespace detail {

Vec3 surface_point(const TriMesh& mesh, const SphereLocator& locator, const Vec3& d) {
  return interpolate(mesh, locator.locate(d));
}

std::vector<std::vector<int>> faces_at_vertices(const std::vector<Tri>& triangles, int num_vertices) {
  std::vector<std::vector<int>> faces(num_vertices);
  for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
    for (int x : triangles[f]) faces[x].push_back(f);
  return faces;
}

std::vector<std::vector<int>> independent_sets(const std::vector<Tri>& triangles,
                                               const std::vector<std::vector<int>>& faces_of) {
  const int nv = static_cast<int>(faces_of.size());
  std::vector<int> colour(nv, -1);
  std::vector<std::vector<int>> sets;
  std::vector<char> taken;
  for (int v = 0; v < nv; ++v) {
    taken.assign(sets.size() + 1, 0);
    for (int f : faces_of[v])
      for (int u : triangles[f])
        if (colour[u] >= 0) taken[colour[u]] = 1;
    const int c = static_cast<int>(std::find(taken.begin(), taken.end(), 0) - taken.begin());
    if (c == static_cast<int>(sets.size())) sets.emplace_back();
    colour[v] = c;
    sets[c].push_back(v);
  }
  return sets;
}

double ring_deviation(const TriMesh& mesh, const SphereLocator& locator, const std::vector<Tri>& triangles,
                      const std::vector<int>& faces, int v, const std::vector<Vec3>& directions,
                      const std::vector<Vec3>& positions) {
  double worst = 0;
  for (int f : faces) {
    const Tri& t = triangles[f];
    worst = std::max(worst, ((positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3 -
                             surface_point(mesh, locator, directions[t[0]] + directions[t[1]] + directions[t[2]]))
                                .norm());
    for (int x : t)
      if (x != v)
        worst = std::max(
            worst,
            ((positions[v] + positions[x]) / 2 - surface_point(mesh, locator, directions[v] + directions[x])).norm());
  }
  return worst;
}

double ring_inner_deviation(const TriMesh& mesh, const SphereLocator& locator, const std::vector<Tri>& triangles,
                            const std::vector<int>& faces, const std::vector<Vec3>& directions,
                            const std::vector<Vec3>& positions) {
  double worst = 0;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[f][k], b = triangles[f][(k + 1) % 3], c = triangles[f][(k + 2) % 3];
      const Vec3 p = 0.5 * positions[a] + 0.25 * (positions[b] + positions[c]);
      worst =
          std::max(worst, (p - surface_point(mesh, locator, 2 * directions[a] + directions[b] + directions[c])).norm());
    }
  return worst;
}

bool ring_positive(const std::vector<Tri>& triangles, const std::vector<int>& faces,
                   const std::vector<Vec3>& directions) {
  for (int f : faces) {
    const Tri& t = triangles[f];
    if (orientation_on_sphere(directions[t[0]], directions[t[1]], directions[t[2]]) <= 0) return false;
  }
  return true;
}

bool ring_nondegenerate(const std::vector<Tri>& triangles, const std::vector<int>& faces,
                        const std::vector<Vec3>& positions) {
  for (int f : faces) {
    const Vec3 &a = positions[triangles[f][0]], &b = positions[triangles[f][1]], &c = positions[triangles[f][2]];
    const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!((b - a).cross(c - a).norm() > 1e-6 * longest)) return false;
  }
  return true;
}

}  // namespace detail

TriMesh remesh(const MappedSurface& surface, const SphereGrid& grid) {
  const SphereLocator locator(surface.mesh->triangles, *surface.directions);
  return {sample_surface(surface, locator, grid.directions), grid.triangles};
}

double detail::agreement_of(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n) {
  const Vec3 m = (b - a).cross(c - a);
  return m.squaredNorm() > 0 ? std::clamp(m.normalized().dot(n), -1.0, 1.0) : 1.0;
}

double detail::face_agreement(const SphereLocator& locator, const std::vector<Vec3>& input_normals,
                              const std::vector<Tri>& triangles, int f, const std::vector<Vec3>& directions,
                              const std::vector<Vec3>& positions) {
  const Tri& t = triangles[f];
  const SphereLocation l = locator.locate(directions[t[0]] + directions[t[1]] + directions[t[2]]);
  return agreement_of(positions[t[0]], positions[t[1]], positions[t[2]], input_normals[l.face]);
}

std::vector<double> normal_agreement(const TriMesh& input, const SphereLocator& locator,
                                     const std::vector<Tri>& triangles, const std::vector<Vec3>& positions,
                                     const std::vector<Vec3>& directions) {
  const std::vector<Vec3> input_normals = face_normals(input);
  std::vector<Vec3> centres(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f)
    centres[f] = directions[triangles[f][0]] + directions[triangles[f][1]] + directions[triangles[f][2]];
  const auto where = locator.locate(centres);
  std::vector<double> result(triangles.size());
  tbb::parallel_for(size_t{0}, triangles.size(), [&](size_t f) {
    const Tri& t = triangles[f];
    result[f] = detail::agreement_of(positions[t[0]], positions[t[1]], positions[t[2]], input_normals[where[f].face]);
  });
  return result;
}

}  // namespace mm
