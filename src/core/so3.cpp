// SO(3) maps and Jacobians; formulas in docs/estimator.md §Manifolds.
#include "core/so3.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace frlio::core::so3 {
namespace {
// Below this angle the closed forms lose precision; use Taylor series (errors ~θ⁴ ≈ 1e-20).
constexpr double kSmallAngle = 1e-5;
}  // namespace

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return {0.5 * (S(2, 1) - S(1, 2)), 0.5 * (S(0, 2) - S(2, 0)), 0.5 * (S(1, 0) - S(0, 1))};
}

Eigen::Matrix3d exp(const Eigen::Vector3d& theta) {
  const double angle2 = theta.squaredNorm();
  const Eigen::Matrix3d K = hat(theta);
  if (angle2 < kSmallAngle * kSmallAngle) {
    return Eigen::Matrix3d::Identity() + K + 0.5 * K * K;
  }
  const double angle = std::sqrt(angle2);
  const double a = std::sin(angle) / angle;
  const double b = (1.0 - std::cos(angle)) / angle2;
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Vector3d log(const Eigen::Matrix3d& R) {
  // Through the quaternion: atan2 is accurate over the whole range, including near π where
  // the trace formula loses the axis.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d qv = q.vec();
  const double s = qv.norm();
  if (s < 1e-150) {
    return 2.0 * qv;  // atan2(s, w)/s → 1/w = 1; avoids 0/0 at the identity
  }
  const double angle = 2.0 * std::atan2(s, q.w());
  return qv * (angle / s);
}

Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& theta) {
  const double angle2 = theta.squaredNorm();
  const Eigen::Matrix3d K = hat(theta);
  if (angle2 < kSmallAngle * kSmallAngle) {
    return Eigen::Matrix3d::Identity() - 0.5 * K + K * K / 6.0;
  }
  const double angle = std::sqrt(angle2);
  const double a = (1.0 - std::cos(angle)) / angle2;
  const double b = (angle - std::sin(angle)) / (angle2 * angle);
  return Eigen::Matrix3d::Identity() - a * K + b * K * K;
}

Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& theta) {
  const double angle2 = theta.squaredNorm();
  const Eigen::Matrix3d K = hat(theta);
  if (angle2 < kSmallAngle * kSmallAngle) {
    return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 12.0;
  }
  const double angle = std::sqrt(angle2);
  const double c = 1.0 / angle2 - (1.0 + std::cos(angle)) / (2.0 * angle * std::sin(angle));
  return Eigen::Matrix3d::Identity() + 0.5 * K + c * K * K;
}

Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& theta) {
  return right_jacobian(-theta);
}

Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& theta) {
  return right_jacobian_inverse(-theta);
}

Eigen::Matrix3d normalise(const Eigen::Matrix3d& R) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d out = svd.matrixU() * svd.matrixV().transpose();
  if (out.determinant() < 0.0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) = -U.col(2);
    out = U * svd.matrixV().transpose();
  }
  return out;
}

}  // namespace frlio::core::so3
