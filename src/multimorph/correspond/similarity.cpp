#include "multimorph/correspond/similarity.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "multimorph/core/errors.h"
#include "multimorph/core/rotation.h"

namespace mm {

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.rotation = rotation.transpose();
  inv.scale = 1.0 / scale;
  inv.translation = -(inv.scale * (inv.rotation * translation));
  return inv;
}

double Similarity::angle_deg() const {
  const double c = std::clamp(0.5 * (rotation.trace() - 1.0), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

Similarity fit_similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                          const std::vector<double>& weights, bool with_scale) {
  if (from.size() != to.size() || from.size() != weights.size())
    throw InvalidInput("fit_similarity: point lists of different sizes");
  double total = 0;
  Vec3 cf = Vec3::Zero(), ct = Vec3::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    total += weights[i];
    cf += weights[i] * from[i];
    ct += weights[i] * to[i];
  }
  if (!(total > 0)) throw InvalidInput("fit_similarity: the weights sum to zero");
  cf /= total;
  ct /= total;
  Mat3 h = Mat3::Zero();
  double var = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    const Vec3 a = from[i] - cf, b = to[i] - ct;
    h += weights[i] * b * a.transpose();
    var += weights[i] * a.squaredNorm();
  }
  Similarity s;
  Mat3 stretch;
  s.rotation = closest_rotation(h, &stretch);
  s.scale = with_scale && var > 0 ? stretch.trace() / var : 1.0;  // Umeyama 1991: tr(D Σ) / var
  if (!(s.scale > 0)) s.scale = 1.0;  // degenerate (all points on one spot or a reflection): keep the size
  s.translation = ct - s.scale * (s.rotation * cf);
  return s;
}

double rms_residual(const Similarity& t, const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                    const std::vector<double>& weights) {
  double sum = 0, total = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    sum += weights[i] * (t(from[i]) - to[i]).squaredNorm();
    total += weights[i];
  }
  return total > 0 ? std::sqrt(sum / total) : 0.0;
}

}  // namespace mm
