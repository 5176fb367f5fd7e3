#include "multimorph/core/rotation.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

namespace mm {

Mat3 closest_rotation(const Mat3& M, Mat3* S) {
  const auto done = [&](const Mat3& R) {
    if (S) *S = 0.5 * (R.transpose() * M + M.transpose() * R);
    return R;
  };
  if (M.determinant() > 0) {
    Mat3 X = M;
    bool scaled = true;
    for (int step = 0; step < 30; ++step) {
      Mat3 cofactor;
      cofactor.col(0) = X.col(1).cross(X.col(2));
      cofactor.col(1) = X.col(2).cross(X.col(0));
      cofactor.col(2) = X.col(0).cross(X.col(1));
      const double det = X.col(0).dot(cofactor.col(0));  // cofactor = det · X⁻ᵀ
      if (!(det > 0) || !std::isfinite(det)) break;
      // γ = (‖X⁻¹‖/‖X‖)^½ until X is near orthogonal, then plain Newton (quadratic from there).
      const double gamma = scaled ? std::sqrt(cofactor.norm() / (det * X.norm())) : 1.0;
      const Mat3 next = 0.5 * (gamma * X + cofactor / (gamma * det));
      const double change = (next - X).norm();
      X = next;
      if (change < 1e-2) scaled = false;
      if (change < 1e-10) return done(X);  // the next step would change X by ~change², below rounding
    }
  }
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return done(U * svd.matrixV().transpose());
}

}  // namespace mm
