// S² maps for gravity; see docs/estimator.md §Manifolds.
#include "core/s2.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include <Eigen/Geometry>

#include "core/so3.hpp"

namespace frlio::core::s2 {
namespace {

// Minimal rotation taking unit a to unit b (a·b > −1): I + [v]× + [v]×²/(1 + c).
Eigen::Matrix3d minimal_rotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d v = a.cross(b);
  const double c = a.dot(b);
  const Eigen::Matrix3d K = so3::hat(v);
  return Eigen::Matrix3d::Identity() + K + K * K / (1.0 + c);
}

// Below this x component the −x̂-referenced branch is used, so 1 + c ≥ 0.5 in either branch.
constexpr double kBranchX = -0.5;

}  // namespace

Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& g) {
  const Eigen::Vector3d u = g.normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R;
  if (u.x() > kBranchX) {
    R = minimal_rotation(x, u);
  } else {
    // Rz(π) maps x̂ to −x̂, then the (well-defined) minimal rotation from −x̂ to û.
    Eigen::Matrix3d Rz_pi = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
    R = minimal_rotation(-x, u) * Rz_pi;
  }
  return R.rightCols<2>();
}

Eigen::Vector3d boxplus(const Eigen::Vector3d& g, const Eigen::Vector2d& delta) {
  return so3::exp(tangent_basis(g) * delta) * g;
}

Eigen::Vector2d boxminus(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d an = a.normalized();
  const Eigen::Vector3d bn = b.normalized();
  const Eigen::Vector3d axis = bn.cross(an);
  const double s = axis.norm();
  const double c = bn.dot(an);
  Eigen::Vector3d theta;
  if (s < 1e-15) {
    // Equal (θ = 0) or antipodal (any perpendicular axis, angle π: take B's first column).
    theta = c > 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(M_PI * tangent_basis(b).col(0));
  } else {
    theta = axis * (std::atan2(s, c) / s);
  }
  return tangent_basis(b).transpose() * theta;
}

Eigen::Matrix<double, 3, 2> boxplus_jacobian(const Eigen::Vector3d& g) {
  return -so3::hat(g) * tangent_basis(g);
}

}  // namespace frlio::core::s2
