#include "multimorph/compat/detail/vertices_under.h"

#include <algorithm>
#include <limits>

#include "multimorph/compat/point_location.h"
#include "multimorph/core/topology.h"

namespace mm::detail {

VerticesUnder::VerticesUnder(const TriMesh& input, const std::vector<Vec3>& map, const std::vector<Tri>& triangles,
                             const std::vector<Vec3>& directions)
    : input_(input),
      map_(map),
      triangles_(triangles),
      twin_(build_topology(TriMesh{directions, triangles}).twin),
      under_(triangles.size()) {
  const std::vector<SphereLocation> where = SphereLocator(triangles, directions).locate(map);
  for (size_t u = 0; u < where.size(); ++u) under_[where[u].face].push_back(static_cast<int>(u));
}

double VerticesUnder::deviation(const std::vector<int>& faces, const std::vector<Vec3>& directions,
                                const std::vector<Vec3>& positions, std::vector<std::pair<int, int>>* sorted) const {
  // Each vertex walks from the face it was under, within `faces` (the moves of other threads change
  // only faces outside them), across the edge it lies most outside of; one that does not arrive
  // (rounding on an edge, an outline the walk would leave) takes the most inside of `faces`.
  std::vector<int> within = faces;
  std::sort(within.begin(), within.end());
  const auto inside_of = [&](int f, const Vec3& d, int* out) {
    const Tri& t = triangles_[f];
    double inside = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
      if (const double s = directions[t[k]].cross(directions[t[(k + 1) % 3]]).dot(d); s < inside) inside = s, *out = k;
    return inside;
  };
  double worst = 0;
  for (int start : faces)
    for (int u : under_[start]) {
      const Vec3& d = map_[u];
      int f = start, out = 0;
      for (size_t steps = 0; inside_of(f, d, &out) < 0; ++steps) {
        const int next = twin_[3 * f + out] < 0 ? -1 : twin_[3 * f + out] / 3;
        if (steps == within.size() || !std::binary_search(within.begin(), within.end(), next)) {
          double best_inside = -std::numeric_limits<double>::infinity();
          for (int g : faces)
            if (const double inside = inside_of(g, d, &out); inside > best_inside) best_inside = inside, f = g;
          break;
        }
        f = next;
      }
      const Tri& t = triangles_[f];
      const Vec3 w = chord_barycentric(directions[t[0]], directions[t[1]], directions[t[2]], d);
      const Vec3 p = w[0] * positions[t[0]] + w[1] * positions[t[1]] + w[2] * positions[t[2]];
      worst = std::max(worst, (p - input_.positions[u]).norm());
      if (sorted) sorted->push_back({f, u});
    }
  return worst;
}

void VerticesUnder::resort(const std::vector<int>& faces, const std::vector<std::pair<int, int>>& sorted) {
  for (int f : faces) under_[f].clear();
  for (const auto& [f, u] : sorted) under_[f].push_back(u);
}

}  // namespace mm::detail
