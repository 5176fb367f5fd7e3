// The supermesh's size limit (overlay.h): a floor from the maps' sizes, checked before any work,
// and the exact count, checked once the crossings are known.
#include <cmath>
#include <cstdio>

#include "multimorph/compat/overlay.h"
#include "multimorph/core/errors.h"

namespace mm {

double supermesh_vertices_floor(const std::vector<int>& map_vertices) {
  double vertices = 0;
  for (size_t i = 0; i < map_vertices.size(); ++i) {
    vertices += map_vertices[i];
    for (size_t j = i + 1; j < map_vertices.size(); ++j)
      vertices += kCrossingsFloorFactor * std::sqrt(static_cast<double>(map_vertices[i]) * map_vertices[j]);
  }
  return vertices;
}

void require_supermesh_vertices(double vertices, double max_vertices, bool estimate) {
  if (vertices <= max_vertices) return;
  char text[200];
  std::snprintf(text, sizeof text,
                "the supermesh would have %s%.3g vertices, more than the limit of %.3g (--max-supermesh raises it; "
                "coarser inputs make it smaller)",
                estimate ? "at least about " : "", vertices, max_vertices);
  throw InvalidInput(text);
}

void require_supermesh_within(const std::vector<int>& map_vertices, double max_vertices) {
  require_supermesh_vertices(supermesh_vertices_floor(map_vertices), max_vertices, true);
}

}  // namespace mm
