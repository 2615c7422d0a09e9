// SO(3) vocabulary: hat/vee, Exp/Log, right/left Jacobians and their inverses (hand-written;
// Sophus is not packaged in Debian bookworm's dev set we build against).
#pragma once

#include <cmath>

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

/// Rodrigues coefficients of Exp(θ) = I + a [θ]× + b [θ]×²: a = sin|θ|/|θ|, b = (1 − cos|θ|)/|θ|².
struct ExpCoefficients {
  double a = 1.0;
  double b = 0.5;
};

/// Below this |θ| (rad) exp_coefficients uses its Taylor series. A point's rotation within one
/// IMU interval (ω·dt, a few mrad) always lands here.
inline constexpr double kExpSeriesAngle = 0.05;

/// Coefficients for angle2 = |θ|². Below kExpSeriesAngle a series through θ⁸: the first omitted
/// terms are θ¹⁰/11! < 3e-21 and θ¹⁰/12! < 3e-22, far below double round-off, and the series
/// avoids the closed form's cancellation in 1 − cos. Above it the closed form, as exp() uses.
[[nodiscard]] inline ExpCoefficients exp_coefficients(double angle2) {
  if (angle2 < kExpSeriesAngle * kExpSeriesAngle) {
    // Horner in x = θ² with multiplications only (a division per term would cost more than
    // the whole rest of deskew's per-point work).
    const double x = angle2;
    constexpr double a1 = -1.0 / 6.0, a2 = 1.0 / 120.0, a3 = -1.0 / 5040.0, a4 = 1.0 / 362880.0;
    constexpr double b1 = -1.0 / 24.0, b2 = 1.0 / 720.0, b3 = -1.0 / 40320.0, b4 = 1.0 / 3628800.0;
    return {1.0 + x * (a1 + x * (a2 + x * (a3 + x * a4))),
            0.5 + x * (b1 + x * (b2 + x * (b3 + x * b4)))};
  }
  const double angle = std::sqrt(angle2);
  return {std::sin(angle) / angle, (1.0 - std::cos(angle)) / angle2};
}

/// Exp(θ) v without forming the matrix: v + a θ×v + b θ×(θ×v) (deskew's per-point rotation).
[[nodiscard]] inline Eigen::Vector3d exp_apply(const Eigen::Vector3d& theta,
                                               const Eigen::Vector3d& v) {
  const ExpCoefficients c = exp_coefficients(theta.squaredNorm());
  // Cross products by hand: Eigen's cross() lives in <Eigen/Geometry>, too heavy for this header.
  const auto cross = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return Eigen::Vector3d(x.y() * y.z() - x.z() * y.y(), x.z() * y.x() - x.x() * y.z(),
                           x.x() * y.y() - x.y() * y.x());
  };
  const Eigen::Vector3d tv = cross(theta, v);
  return v + c.a * tv + c.b * cross(theta, tv);
}

}  // namespace frlio::core::so3
