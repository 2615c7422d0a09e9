// IMU kinematics, its error-state Jacobians and process noise; derivation in docs/estimator.md.
#include "core/imu_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/s2.hpp"
#include "core/so3.hpp"

namespace frlio::core {

AccelNormaliser AccelNormaliser::from_static_mean(double mean_norm_raw, AccelerationUnit unit,
                                                  double gravity_m_s2, bool rescale_to_gravity) {
  AccelNormaliser n;
  if (unit == AccelerationUnit::kAuto) {
    // A static IMU measures |g|: ~1 in g, ~9.8 in m/s². 4 sits far from both.
    unit = mean_norm_raw < 4.0 ? AccelerationUnit::kG : AccelerationUnit::kMetersPerSecond2;
  }
  n.unit_ = unit;
  if (rescale_to_gravity && mean_norm_raw > 0.0) {
    n.scale_ = gravity_m_s2 / mean_norm_raw;
  } else {
    n.scale_ = unit == AccelerationUnit::kG ? gravity_m_s2 : 1.0;
  }
  return n;
}

ImuInput midpoint_input(const ImuSample& a, const ImuSample& b, const AccelNormaliser& normaliser) {
  ImuInput u;
  u.gyro_rad_s = 0.5 * (a.gyro_rad_s + b.gyro_rad_s);
  u.acc_m_s2 = normaliser.to_m_s2(0.5 * (a.acc_raw + b.acc_raw));
  return u;
}

NavState integrate(const NavState& x, const ImuInput& u, double dt_s) {
  NavState out = x;
  const Eigen::Vector3d omega = u.gyro_rad_s - x.b_g;
  const Eigen::Vector3d a_w = x.R_w_i * (u.acc_m_s2 - x.b_a) + x.g_w;
  out.R_w_i = x.R_w_i * so3::exp(omega * dt_s);
  out.p_w_i = x.p_w_i + x.v_w * dt_s + 0.5 * a_w * (dt_s * dt_s);
  out.v_w = x.v_w + a_w * dt_s;
  out.t_ns = x.t_ns + static_cast<int64_t>(std::llround(dt_s * 1e9));
  return out;
}

NavState propagate_state(const NavState& x, const ImuSample& a, const ImuSample& b,
                         const AccelNormaliser& normaliser) {
  const int64_t t0 = std::max(a.t_ns, x.t_ns);
  if (b.t_ns <= t0) return x;
  NavState out = integrate(x, midpoint_input(a, b, normaliser), 1e-9 * double(b.t_ns - t0));
  out.t_ns = b.t_ns;
  return out;
}

PropagationJacobians propagation_jacobians(const NavState& x, const ImuInput& u, double dt) {
  PropagationJacobians J;
  J.F_x.setIdentity();
  J.F_w.setZero();
  const Eigen::Vector3d omega_dt = (u.gyro_rad_s - x.b_g) * dt;
  const Eigen::Vector3d a_b = u.acc_m_s2 - x.b_a;
  const Eigen::Matrix3d Jr = so3::right_jacobian(omega_dt);
  const double half_dt2 = 0.5 * dt * dt;
  // δa_w = −R[a_b]× δθ − R δb_a − R n_a + (−[g]× B) δg
  const Eigen::Matrix3d A_theta = -x.R_w_i * so3::hat(a_b);
  const Eigen::Matrix3d A_ba = -x.R_w_i;
  const Eigen::Matrix<double, 3, 2> A_g = s2::boxplus_jacobian(x.g_w);

  J.F_x.block<3, 3>(kIdxP, kIdxV) = Eigen::Matrix3d::Identity() * dt;
  J.F_x.block<3, 3>(kIdxP, kIdxR) = A_theta * half_dt2;
  J.F_x.block<3, 3>(kIdxP, kIdxBa) = A_ba * half_dt2;
  J.F_x.block<3, 2>(kIdxP, kIdxG) = A_g * half_dt2;
  J.F_x.block<3, 3>(kIdxR, kIdxR) = so3::exp(-omega_dt);
  J.F_x.block<3, 3>(kIdxR, kIdxBg) = -Jr * dt;
  J.F_x.block<3, 3>(kIdxV, kIdxR) = A_theta * dt;
  J.F_x.block<3, 3>(kIdxV, kIdxBa) = A_ba * dt;
  J.F_x.block<3, 2>(kIdxV, kIdxG) = A_g * dt;

  J.F_w.block<3, 3>(kIdxR, 0) = -Jr * dt;
  J.F_w.block<3, 3>(kIdxP, 3) = A_ba * half_dt2;
  J.F_w.block<3, 3>(kIdxV, 3) = A_ba * dt;
  J.F_w.block<3, 3>(kIdxBg, 6) = Eigen::Matrix3d::Identity() * dt;
  J.F_w.block<3, 3>(kIdxBa, 9) = Eigen::Matrix3d::Identity() * dt;
  return J;
}

Eigen::Matrix<double, 12, 12> process_noise(const ImuNoiseParams& noise, double dt_s) {
  // F_w carries Δt, so Q = cov gives cov·Δt² per step (FAST-LIO); a density needs Q = cov/Δt.
  const double s = noise.continuous_time ? 1.0 / std::max(dt_s, 1e-9) : 1.0;
  Eigen::Matrix<double, 12, 1> q;
  q << Eigen::Vector3d::Constant(noise.gyr_cov * s), Eigen::Vector3d::Constant(noise.acc_cov * s),
      Eigen::Vector3d::Constant(noise.b_gyr_cov * s),
      Eigen::Vector3d::Constant(noise.b_acc_cov * s);
  return q.asDiagonal();
}

void propagate_with_covariance(NavState& x, StateMatrix& P, const ImuInput& u, double dt_s,
                               const ImuNoiseParams& noise) {
  const PropagationJacobians J = propagation_jacobians(x, u, dt_s);
  const Eigen::Matrix<double, 12, 12> Q = process_noise(noise, dt_s);
  P = J.F_x * P * J.F_x.transpose() + J.F_w * Q * J.F_w.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  x = integrate(x, u, dt_s);
}

}  // namespace frlio::core
