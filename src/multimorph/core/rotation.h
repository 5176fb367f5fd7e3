#pragma once
//! The proper rotation nearest to a 3×3 matrix: the one computation behind every fitted rotation
//! (the Kabsch and similarity fits, the as-rigid-as-possible local step, the rigid blend's polar
//! decomposition).
#include <Eigen/Core>

namespace mm {

using Mat3 = Eigen::Matrix3d;

//! The rotation R (det +1) minimizing ‖R − M‖_F; with `S`, also S = Rᵀ M, symmetric (M = R S; for
//! det M > 0 the polar decomposition). trace S is the sum of M's singular values, the smallest
//! negated where det M < 0. Where det M > 0, by Higham's scaled Newton iteration
//! X ← ½ (γ X + X⁻ᵀ/γ) (Higham 1986, "Computing the polar decomposition"), faster than an SVD (the
//! rigid blend's preparation, 100k vertices × 8 objects: 1.45 s against 1.92 s); otherwise, or where the iteration does
//! not settle (M nearly singular, not finite), from the SVD M = U Σ Vᵀ: R = U D Vᵀ, D = diag(1, 1, det(U Vᵀ)).
[[nodiscard]] Mat3 closest_rotation(const Mat3& M, Mat3* S = nullptr);

}  // namespace mm
