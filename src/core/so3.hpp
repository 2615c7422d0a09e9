// SO(3) vocabulary: hat/vee, Exp/Log, right/left Jacobians and their inverses (hand-written;
// Sophus is not packaged in Debian bookworm's dev set we build against).
#pragma once

#include <Eigen/Core>

namespace frlio::core::so3 {

/// [v]×, the skew matrix with [v]× w = v × w.
[[nodiscard]] Eigen::Matrix3d hat(const Eigen::Vector3d& v);
/// Inverse of hat (reads the skew part).
[[nodiscard]] Eigen::Vector3d vee(const Eigen::Matrix3d& S);
/// Exp(θ): rotation by |θ| about θ/|θ| (Rodrigues; Taylor branch near 0).
[[nodiscard]] Eigen::Matrix3d exp(const Eigen::Vector3d& theta);
/// Log(R) ∈ so(3) with |θ| ≤ π (stable near 0 and near π).
[[nodiscard]] Eigen::Vector3d log(const Eigen::Matrix3d& R);
/// Right Jacobian: Exp(θ + δ) ≈ Exp(θ) Exp(Jr(θ) δ).
[[nodiscard]] Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& theta);
/// Jr⁻¹: Log(Exp(θ) Exp(δ)) ≈ θ + Jr⁻¹(θ) δ.
[[nodiscard]] Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& theta);
/// Left Jacobian Jl(θ) = Jr(−θ): Exp(θ + δ) ≈ Exp(Jl(θ) δ) Exp(θ).
[[nodiscard]] Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& theta);
[[nodiscard]] Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& theta);
/// Nearest rotation (SVD projection), for re-orthonormalising accumulated products.
[[nodiscard]] Eigen::Matrix3d normalise(const Eigen::Matrix3d& R);

}  // namespace frlio::core::so3
