// The quality report of one output against its input (detail/methods.h).
#include <cmath>
#include <numbers>

#include "multimorph/compat/detail/methods.h"
#include "multimorph/measure/distance.h"

namespace mm::detail {
namespace {

// Angle between each output face's normal and the input's normal where the face's centre maps
// (`directions`: the output's vertices on the sphere).
void normal_deviation(const TriMesh& input, const SphereLocator& locator, const TriMesh& output,
                      const std::vector<Vec3>& directions, CompatInputReport& r) {
  const std::vector<double> agreement =
      normal_agreement(input, locator, output.triangles, output.positions, directions);
  double sum = 0, worst = 0, area = 0, folded_area = 0;
  for (size_t f = 0; f < agreement.size(); ++f) {
    const double angle = std::acos(agreement[f]) * 180.0 / std::numbers::pi;
    const Tri& t = output.triangles[f];
    const double a =
        (output.positions[t[1]] - output.positions[t[0]]).cross(output.positions[t[2]] - output.positions[t[0]]).norm();
    worst = std::max(worst, angle);
    if (agreement[f] < kFoldCosine) ++r.folded_faces, folded_area += a;
    sum += a * angle;
    area += a;
  }
  r.max_normal_deviation_deg = worst;
  r.mean_normal_deviation_deg = area > 0 ? sum / area : 0;
  r.folded_area_fraction = area > 0 ? folded_area / area : 0;
}

}  // namespace

void measure_output(const TriMesh& input, const SphereLocator& locator, const TriMesh& output,
                    const std::vector<Vec3>& directions, CompatInputReport& r) {
  const double diag = bounding_box(input).diagonal();
  const SurfaceDistance d = surface_distance(output, input, {.face_samples = std::max(50000, 2 * input.num_faces())});
  r.hausdorff = d.hausdorff() / diag;
  r.rms = d.rms() / diag;
  normal_deviation(input, locator, output, directions, r);
}

}  // namespace mm::detail
