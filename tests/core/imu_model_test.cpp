// IMU model: Jacobians vs finite differences, analytic motions, unit normalisation, noise
// convention.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/imu_model.hpp"
#include "core/s2.hpp"
#include "core/so3.hpp"

namespace frlio::core {
namespace {

constexpr double kG = 9.80665;

NavState sample_state() {
  NavState x;
  x.p_w_i = {1.0, -2.0, 0.5};
  x.R_w_i = so3::exp(Eigen::Vector3d(0.3, -0.5, 1.2));
  x.R_i_l = so3::exp(Eigen::Vector3d(0.01, 0.02, -0.03));
  x.t_i_l = {0.05, -0.02, 0.04};
  x.v_w = {0.7, -0.3, 0.2};
  x.b_g = {0.01, -0.02, 0.005};
  x.b_a = {0.1, 0.05, -0.08};
  x.g_w = s2::boxplus(Eigen::Vector3d(0, 0, -kG), Eigen::Vector2d(0.05, -0.03));
  return x;
}

ImuInput sample_input() {
  ImuInput u;
  u.gyro_rad_s = {0.8, -1.5, 2.0};
  u.acc_m_s2 = {1.0, -0.5, 9.5};
  return u;
}

// integrate() with the noise w = [n_g n_a n_bg n_ba] entering as the model defines it.
NavState integrate_noisy(const NavState& x, const ImuInput& u, double dt,
                         const Eigen::Matrix<double, 12, 1>& w) {
  ImuInput un = u;
  un.gyro_rad_s -= w.segment<3>(0);
  un.acc_m_s2 -= w.segment<3>(3);
  NavState y = integrate(x, un, dt);
  y.b_g += w.segment<3>(6) * dt;
  y.b_a += w.segment<3>(9) * dt;
  return y;
}

TEST(ImuModel, StateJacobianMatchesFiniteDifferences) {
  const NavState x = sample_state();
  const ImuInput u = sample_input();
  for (double dt : {0.005, 0.05}) {
    const PropagationJacobians J = propagation_jacobians(x, u, dt);
    const NavState y0 = integrate(x, u, dt);
    StateMatrix Fn;
    constexpr double h = 1e-6;
    for (int k = 0; k < kStateDim; ++k) {
      const StateVector e = StateVector::Unit(k) * h;
      Fn.col(k) = (boxminus(integrate(boxplus(x, e), u, dt), y0) -
                   boxminus(integrate(boxplus(x, -e), u, dt), y0)) /
                  (2 * h);
    }
    EXPECT_LT((J.F_x - Fn).cwiseAbs().maxCoeff(), 1e-8) << "dt " << dt << "\n" << J.F_x - Fn;
  }
}

TEST(ImuModel, NoiseJacobianMatchesFiniteDifferences) {
  const NavState x = sample_state();
  const ImuInput u = sample_input();
  const double dt = 0.01;
  const PropagationJacobians J = propagation_jacobians(x, u, dt);
  const NavState y0 = integrate(x, u, dt);
  Eigen::Matrix<double, kStateDim, 12> Fn;
  constexpr double h = 1e-6;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Matrix<double, 12, 1> e = Eigen::Matrix<double, 12, 1>::Unit(k) * h;
    Fn.col(k) =
        (boxminus(integrate_noisy(x, u, dt, e), y0) - boxminus(integrate_noisy(x, u, dt, -e), y0)) /
        (2 * h);
  }
  EXPECT_LT((J.F_w - Fn).cwiseAbs().maxCoeff(), 1e-9) << J.F_w - Fn;
}

TEST(ImuModel, StaticImuCancelsGravity) {
  NavState x;
  x.R_w_i = so3::exp(Eigen::Vector3d(0.2, -0.1, 0.7));
  ImuInput u;
  u.acc_m_s2 = x.R_w_i.transpose() * Eigen::Vector3d(0, 0, kG);  // specific force at rest
  for (int i = 0; i < 200; ++i) x = integrate(x, u, 0.005);
  EXPECT_LT(x.p_w_i.norm(), 1e-12);
  EXPECT_LT(x.v_w.norm(), 1e-12);
  EXPECT_EQ(x.t_ns, 1'000'000'000);
}

TEST(ImuModel, PureRotationEqualsExpOmegaT) {
  NavState x;
  x.g_w.setZero();  // no gravity, no acceleration: only attitude moves
  ImuInput u;
  u.gyro_rad_s = {0.4, -1.1, 2.3};
  x.b_g = {0.1, 0.1, -0.2};
  for (int i = 0; i < 400; ++i) x = integrate(x, u, 0.005);
  const Eigen::Matrix3d expected = so3::exp((u.gyro_rad_s - x.b_g) * 2.0);
  EXPECT_LT((x.R_w_i - expected).norm(), 1e-12);
  EXPECT_LT(x.p_w_i.norm(), 1e-15);
}

TEST(ImuModel, ConstantAccelerationGivesHalfATSquared) {
  NavState x;
  x.v_w = {0.5, 0, 0};
  ImuInput u;
  u.acc_m_s2 = {1.5, -0.5, kG + 0.25};  // level body: a_w = (1.5, −0.5, 0.25)
  const int n = 300;
  const double dt = 0.005, T = n * dt;
  for (int i = 0; i < n; ++i) x = integrate(x, u, dt);
  const Eigen::Vector3d a(1.5, -0.5, 0.25);
  const Eigen::Vector3d p_expected = Eigen::Vector3d(0.5, 0, 0) * T + 0.5 * a * T * T;
  EXPECT_LT((x.p_w_i - p_expected).norm(), 1e-12);
  EXPECT_LT((x.v_w - (Eigen::Vector3d(0.5, 0, 0) + a * T)).norm(), 1e-12);
}

TEST(ImuModel, PropagateStateUsesMidpointAndStateTime) {
  const AccelNormaliser n;  // m/s²
  ImuSample a, b;
  a.t_ns = 1000;
  b.t_ns = 1000 + 5'000'000;
  a.acc_raw = {0, 0, kG};
  b.acc_raw = {2, 0, kG};
  NavState x;
  x.t_ns = 1000 + 1'000'000;  // state already 1 ms into the interval
  const NavState y = propagate_state(x, a, b, n);
  EXPECT_EQ(y.t_ns, b.t_ns);
  EXPECT_NEAR(y.v_w.x(), 1.0 * 0.004, 1e-15);         // midpoint 1 m/s² over 4 ms
  EXPECT_EQ(propagate_state(y, a, b, n).v_w, y.v_w);  // b not after the state: unchanged
}

TEST(AccelNormaliser, GAndMetresPerSecondSquaredGiveIdenticalInputs) {
  const double raw_norm_g = 1.0013;
  const AccelNormaliser ng =
      AccelNormaliser::from_static_mean(raw_norm_g, AccelerationUnit::kAuto, kG, true);
  const AccelNormaliser nm =
      AccelNormaliser::from_static_mean(raw_norm_g * kG, AccelerationUnit::kAuto, kG, true);
  EXPECT_EQ(ng.unit(), AccelerationUnit::kG);
  EXPECT_EQ(nm.unit(), AccelerationUnit::kMetersPerSecond2);
  const Eigen::Vector3d raw(0.1, -0.2, 1.0);
  EXPECT_LT((ng.to_m_s2(raw) - nm.to_m_s2(raw * kG)).norm(), 1e-14);
  EXPECT_NEAR(ng.to_m_s2(Eigen::Vector3d(0, 0, raw_norm_g)).z(), kG, 1e-12);
  const AccelNormaliser pure =
      AccelNormaliser::from_static_mean(raw_norm_g, AccelerationUnit::kAuto, kG, false);
  EXPECT_DOUBLE_EQ(pure.scale(), kG);
}

TEST(ImuModel, ProcessNoiseConventions) {
  ImuNoiseParams noise;
  noise.acc_cov = 0.1;
  noise.gyr_cov = 0.2;
  const double dt = 0.005;
  NavState x;
  ImuInput u;
  u.acc_m_s2 = {0, 0, kG};
  StateMatrix P = StateMatrix::Zero();
  NavState x1 = x;
  propagate_with_covariance(x1, P, u, dt, noise);
  // FAST-LIO: per-sample variance scaled by Δt² (Δt inside F_w).
  EXPECT_NEAR(P(kIdxV, kIdxV), 0.1 * dt * dt, 1e-18);
  EXPECT_NEAR(P(kIdxR, kIdxR), 0.2 * dt * dt, 1e-18);
  noise.continuous_time = true;
  P.setZero();
  x1 = x;
  propagate_with_covariance(x1, P, u, dt, noise);
  EXPECT_NEAR(P(kIdxV, kIdxV), 0.1 * dt, 1e-15);  // density × Δt
  EXPECT_NEAR(P(kIdxR, kIdxR), 0.2 * dt, 1e-15);
  EXPECT_TRUE(P.isApprox(P.transpose()));
}

// The structured covariance step equals the dense products it replaces, and falls back to them
// for a Jacobian of another structure.
TEST(ImuModel, PropagateCovarianceEqualsDenseProducts) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  auto vec = [&] { return Eigen::Vector3d(n(rng), n(rng), n(rng)); };
  for (int trial = 0; trial < 20; ++trial) {
    NavState x;
    x.R_w_i = so3::exp(vec());
    x.v_w = vec();
    x.b_g = 0.01 * vec();
    x.b_a = 0.1 * vec();
    x.g_w = Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), -9.81);
    StateMatrix A;
    for (int r = 0; r < kStateDim; ++r)
      for (int c = 0; c < kStateDim; ++c) A(r, c) = n(rng);
    const StateMatrix P = A * A.transpose() * 1e-3 + StateMatrix::Identity() * 1e-6;
    const ImuInput u{vec(), vec() + Eigen::Vector3d(0, 0, kG)};
    ImuNoiseParams noise;
    noise.continuous_time = trial % 2 == 0;
    PropagationJacobians J = propagation_jacobians(x, u, 0.005);
    if (trial >= 10) J.F_x(kIdxBg, kIdxP) = 0.3;  // not the model's structure: dense fallback
    const Eigen::Matrix<double, 12, 12> Q = process_noise(noise, 0.005);
    const StateMatrix dense = J.F_x * P * J.F_x.transpose() + J.F_w * Q * J.F_w.transpose();
    const StateMatrix fast = propagate_covariance(P, J, Q);
    EXPECT_LT((fast - dense).cwiseAbs().maxCoeff(), 1e-13 * dense.cwiseAbs().maxCoeff());
    EXPECT_EQ(fast, fast.transpose());
  }
}

}  // namespace
}  // namespace frlio::core
