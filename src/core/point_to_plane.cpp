// Plane fit, point-to-plane residual and Jacobian (right perturbations; docs/estimator.md §Update).
#include "core/point_to_plane.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/so3.hpp"

namespace frlio::core {

bool fit_plane(std::span<const Eigen::Vector3f> points, double threshold_m, Plane& out) {
  const std::size_t k = points.size();
  if (k < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) c += p.cast<double>();
  c /= double(k);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d q = p.cast<double>() - c;
    scatter.noalias() += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(scatter);            // ascending eigenvalues
  constexpr double kMinSpread2 = 1e-4;  // (1 cm)² per point in the second direction
  if (!(es.eigenvalues()(1) > kMinSpread2 * double(k))) return false;
  const Eigen::Vector3d n = es.eigenvectors().col(0).normalized();
  if (!n.allFinite()) return false;
  const double d = -n.dot(c);
  for (const Eigen::Vector3f& p : points) {
    if (std::abs(n.dot(p.cast<double>()) + d) > threshold_m) return false;
  }
  out.n = n;
  out.d = d;
  out.c = c;
  out.e1 = es.eigenvectors().col(1);
  out.e2 = es.eigenvectors().col(2);
  out.inv_scatter1 = 1.0 / es.eigenvalues()(1);  // > kMinSpread2 * k, checked above
  out.inv_scatter2 = 1.0 / es.eigenvalues()(2);
  out.fit_variance_m2 = k > 3 ? std::max(es.eigenvalues()(0), 0.0) / double(k - 3) : 0.0;
  out.k = static_cast<int>(k);
  return true;
}

double plane_offset_variance_ratio(const Plane& plane, const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d off = p_w - plane.c;
  const double a1 = off.dot(plane.e1);
  const double a2 = off.dot(plane.e2);
  return (plane.k > 0 ? 1.0 / double(plane.k) : 0.0) + a1 * a1 * plane.inv_scatter1 +
         a2 * a2 * plane.inv_scatter2;
}

double point_to_plane_residual(const NavState& x, const Eigen::Vector3d& p_l, const Plane& plane) {
  const Eigen::Vector3d p_w = x.R_w_i * (x.R_i_l * p_l + x.t_i_l) + x.p_w_i;
  return plane.n.dot(p_w) + plane.d;
}

Eigen::Matrix<double, kMeasDim, 1> point_to_plane_jacobian(const NavState& x,
                                                           const Eigen::Vector3d& p_l,
                                                           const Eigen::Vector3d& n,
                                                           bool with_extrinsic) {
  Eigen::Matrix<double, kMeasDim, 1> h;
  const Eigen::Vector3d p_i = x.R_i_l * p_l + x.t_i_l;
  const Eigen::Vector3d n_i = x.R_w_i.transpose() * n;  // normal in the IMU frame
  h.segment<3>(kIdxP) = n;
  h.segment<3>(kIdxR) = p_i.cross(n_i);
  if (with_extrinsic) {
    h.segment<3>(kIdxRil) = p_l.cross(x.R_i_l.transpose() * n_i);
    h.segment<3>(kIdxTil) = n_i;
  } else {
    h.segment<6>(kIdxRil).setZero();
  }
  return h;
}

}  // namespace frlio::core
