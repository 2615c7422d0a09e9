// IMU kinematics, its error-state Jacobians and process noise; derivation in docs/estimator.md.
#include "core/imu_model.hpp"

#include <algorithm>
#include <array>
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

namespace {

constexpr std::array<int, 3> kMovedRows = {kIdxP, kIdxR, kIdxV};                  // of F_x
constexpr std::array<int, 5> kNoisyRows = {kIdxP, kIdxR, kIdxV, kIdxBg, kIdxBa};  // of F_w

template <std::size_t N>
bool in_blocks(int row, const std::array<int, N>& blocks) {
  for (const int b : blocks) {
    if (row >= b && row < b + 3) return true;
  }
  return false;
}

// Whether J has the structure propagate_covariance's short cut relies on.
bool has_propagation_structure(const PropagationJacobians& J) {
  for (int r = 0; r < kStateDim; ++r) {
    if (!in_blocks(r, kMovedRows)) {
      for (int c = 0; c < kStateDim; ++c) {
        if (J.F_x(r, c) != (r == c ? 1.0 : 0.0)) return false;
      }
    }
    if (!in_blocks(r, kNoisyRows) && !J.F_w.row(r).isZero(0.0)) return false;
  }
  return true;
}

}  // namespace

StateMatrix propagate_covariance(const StateMatrix& P, const PropagationJacobians& J,
                                 const Eigen::Matrix<double, 12, 12>& Q) {
  if (!has_propagation_structure(J) || !Q.isDiagonal(0.0)) {
    const StateMatrix dense = J.F_x * P * J.F_x.transpose() + J.F_w * Q * J.F_w.transpose();
    return 0.5 * (dense + dense.transpose());
  }
  // F_x is the identity outside the rows of p, θ and v, so F_x P F_xᵀ only recomputes those 9
  // rows and then those 9 columns (~2.5× fewer operations than two dense products; this runs at
  // every IMU sample, in the estimator and on the flight layer's IMU thread).
  Eigen::Matrix<double, 9, kStateDim> F_rows;
  for (int b = 0; b < 3; ++b) F_rows.middleRows<3>(3 * b) = J.F_x.middleRows<3>(kMovedRows[b]);
  StateMatrix M = P;
  const Eigen::Matrix<double, 9, kStateDim> FP = F_rows * P;
  for (int b = 0; b < 3; ++b) M.middleRows<3>(kMovedRows[b]) = FP.middleRows<3>(3 * b);
  const Eigen::Matrix<double, kStateDim, 9> MFt = M * F_rows.transpose();
  for (int b = 0; b < 3; ++b) M.middleCols<3>(kMovedRows[b]) = MFt.middleCols<3>(3 * b);
  // F_w Q F_wᵀ on the 15 rows F_w has (θ, p, v, b_g, b_a).
  Eigen::Matrix<double, 15, 12> G;
  for (int b = 0; b < 5; ++b) G.middleRows<3>(3 * b) = J.F_w.middleRows<3>(kNoisyRows[b]);
  const Eigen::Matrix<double, 15, 15> GQGt = G * Q.diagonal().asDiagonal() * G.transpose();
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      M.block<3, 3>(kNoisyRows[r], kNoisyRows[c]) += GQGt.block<3, 3>(3 * r, 3 * c);
    }
  }
  return 0.5 * (M + M.transpose());
}

void propagate_with_covariance(NavState& x, StateMatrix& P, const ImuInput& u, double dt_s,
                               const ImuNoiseParams& noise) {
  const PropagationJacobians J = propagation_jacobians(x, u, dt_s);
  P = propagate_covariance(P, J, process_noise(noise, dt_s));
  x = integrate(x, u, dt_s);
}

}  // namespace frlio::core
