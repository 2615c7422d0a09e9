// Standstill hold; see standstill.hpp and docs/estimator.md §Standstill hold.
#include "core/standstill.hpp"

#include <Eigen/Cholesky>

#include "core/iterated_update.hpp"

namespace frlio::core {

void StandstillLatch::arm(const Eigen::Vector3d& acc_m_s2, const Eigen::Vector3d& gyro_rad_s,
                          const Eigen::Vector3d& p_w) {
  if (!params_.enabled) {
    state_ = StandstillState::kOff;
    return;
  }
  acc0_ = acc_m_s2;
  gyro0_ = gyro_rad_s;
  p0_ = p_w;
  state_ = StandstillState::kHolding;
}

void StandstillLatch::observe_interval(const Eigen::Vector3d& mean_acc_m_s2,
                                       const Eigen::Vector3d& mean_gyro_rad_s) {
  if (!holding()) return;
  // Written so that NaN compares as motion.
  if (!((mean_gyro_rad_s - gyro0_).norm() <= params_.max_gyro_change_rad_s)) {
    state_ = StandstillState::kReleasedRotation;
  } else if (!((mean_acc_m_s2 - acc0_).norm() <= params_.max_acc_change_m_s2)) {
    state_ = StandstillState::kReleasedAcceleration;
  }
}

void StandstillLatch::observe_gap() {
  if (holding()) state_ = StandstillState::kReleasedImuGap;
}

void StandstillLatch::observe_position(const Eigen::Vector3d& p_w) {
  if (holding() && !((p_w - p0_).norm() <= params_.max_displacement_m)) {
    state_ = StandstillState::kReleasedDisplacement;
  }
}

void fuse_zero_velocity(NavState& x, StateMatrix& P, double sigma_m_s) {
  const Eigen::Matrix3d S =
      P.block<3, 3>(kIdxV, kIdxV) + sigma_m_s * sigma_m_s * Eigen::Matrix3d::Identity();
  const Eigen::LLT<Eigen::Matrix3d> llt(S);
  if (!S.allFinite() || !x.v_w.allFinite() || llt.info() != Eigen::Success) return;
  // K = P Hᵀ S⁻¹ with H selecting v: P's velocity columns times S⁻¹ (S symmetric).
  const Eigen::Matrix<double, kStateDim, 3> K = llt.solve(P.middleRows<3>(kIdxV)).transpose();
  const StateVector dx = K * (-x.v_w);
  const NavState x_prior = x;
  x = boxplus(x_prior, dx);  // keeps t_ns
  const StateMatrix P_post = P - K * P.middleRows<3>(kIdxV);
  // The posterior is the error's covariance at the prior; re-expressed at the new state as the
  // iterated update does (the rotation and gravity blocks move with the correction).
  P = transport_covariance(x_prior, x, 0.5 * (P_post + P_post.transpose()));
}

}  // namespace frlio::core
