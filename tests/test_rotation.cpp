#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <random>

#include "multimorph/core/rotation.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {
namespace {

// The nearest proper rotation by the textbook SVD route, as the reference.
Mat3 nearest_by_svd(const Mat3& M) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// Random matrices of every kind the fits meet — well conditioned, stretched a thousandfold,
// mirrored (det < 0), of rank 2 (a flat ring's covariance) — give the SVD's rotation, a proper one,
// and M = R S with S symmetric.
TEST(Rotation, ClosestRotationIsTheSvdsOneForEveryKindOfMatrix) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random_rotation = [&] {
    return Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  };
  for (int k = 0; k < 400; ++k) {
    const Vec3 sigma = k % 4 == 0   ? Vec3(1 + u(rng), 1 + u(rng), 1 + u(rng))
                       : k % 4 == 1 ? Vec3(1000, 1 + u(rng), 1e-3)
                       : k % 4 == 2 ? Vec3(1 + u(rng), 1 + u(rng), -0.5)
                                    : Vec3(2 + u(rng), 1 + u(rng), 0);
    const Mat3 M = random_rotation() * sigma.asDiagonal() * random_rotation().transpose();
    Mat3 S;
    const Mat3 R = closest_rotation(M, &S);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << k;
    EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-12) << k;
    EXPECT_LT((R - nearest_by_svd(M)).norm(), 1e-9) << k;
    EXPECT_LT((S - S.transpose()).norm(), 1e-12 * M.norm()) << k;
    EXPECT_LT((R * S - M).norm(), 1e-12 * M.norm()) << k;
  }
  EXPECT_LT((closest_rotation(Mat3::Identity()) - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(closest_rotation(-Mat3::Identity()).determinant(), 1.0, 1e-12);  // no unique answer: any proper one
}

}  // namespace
}  // namespace mm
