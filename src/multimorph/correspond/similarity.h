#pragma once
//! Similarity transforms p -> s R p + t fitted to corresponding points (Umeyama 1991): the rigid
//! part of registration, and `compat --register`.
#include <vector>

#include "multimorph/compat/align.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

struct Similarity {
  Mat3 rotation = Mat3::Identity();  //!< det +1
  double scale = 1.0;
  Vec3 translation = Vec3::Zero();

  [[nodiscard]] Vec3 operator()(const Vec3& p) const { return scale * (rotation * p) + translation; }
  [[nodiscard]] Similarity inverse() const;
  //! The rotation's angle in degrees (0..180).
  [[nodiscard]] double angle_deg() const;
};

//! The similarity (or, with `with_scale` false, the rigid motion) minimizing
//! Σ w_i |s R from_i + t - to_i|², det R = +1. \pre equal sizes, weights >= 0 with a positive sum.
[[nodiscard]] Similarity fit_similarity(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                        const std::vector<double>& weights, bool with_scale = true);

//! sqrt(Σ w_i |T(from_i) - to_i|² / Σ w_i).
[[nodiscard]] double rms_residual(const Similarity& t, const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                  const std::vector<double>& weights);

}  // namespace mm
