// The standstill hold: the latch's release rules, and the zero-velocity update against the
// information form of the Kalman update.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "core/standstill.hpp"

namespace frlio::core {
namespace {

StandstillParams enabled() {
  StandstillParams p;
  p.enabled = true;
  return p;
}

const Eigen::Vector3d kAcc0(0.1, -0.2, 9.8);
const Eigen::Vector3d kGyro0(0.004, -0.002, 0.001);  // init's mean: the gyro bias

TEST(StandstillLatch, HoldsWhileTheImuMatchesInitAndNeverReturns) {
  StandstillLatch latch(enabled());
  EXPECT_FALSE(latch.holding());  // not armed yet
  latch.arm(kAcc0, kGyro0, Eigen::Vector3d::Zero());
  ASSERT_TRUE(latch.holding());
  // Vibration residuals below the thresholds: still standing.
  for (int k = 0; k < 50; ++k) {
    latch.observe_interval(kAcc0 + Eigen::Vector3d(0.2, -0.1, 0.15),
                           kGyro0 + Eigen::Vector3d(0.005, 0.0, -0.005));
    latch.observe_position(Eigen::Vector3d(0.01, -0.02, 0.03));
  }
  EXPECT_TRUE(latch.holding());
  latch.observe_interval(kAcc0, kGyro0 + Eigen::Vector3d(0.0, 0.011, 0.0));  // turning
  EXPECT_EQ(latch.state(), StandstillState::kReleasedRotation);
  latch.observe_interval(kAcc0, kGyro0);  // standing again: the hold stays off
  EXPECT_FALSE(latch.holding());
  latch.arm(kAcc0, kGyro0, Eigen::Vector3d::Zero());  // only a new init arms it again
  EXPECT_TRUE(latch.holding());
}

TEST(StandstillLatch, EachReleaseRule) {
  const auto armed = [] {
    StandstillLatch l(enabled());
    l.arm(kAcc0, kGyro0, Eigen::Vector3d(1.0, 2.0, 3.0));
    return l;
  };
  StandstillLatch a = armed();
  a.observe_interval(kAcc0 + Eigen::Vector3d(0.0, 0.0, 0.31), kGyro0);  // thrust change
  EXPECT_EQ(a.state(), StandstillState::kReleasedAcceleration);
  StandstillLatch d = armed();
  d.observe_position(Eigen::Vector3d(1.0, 2.0, 3.06));
  EXPECT_EQ(d.state(), StandstillState::kReleasedDisplacement);
  StandstillLatch g = armed();
  g.observe_gap();
  EXPECT_EQ(g.state(), StandstillState::kReleasedImuGap);
  StandstillLatch n = armed();
  n.observe_interval(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), kGyro0);
  EXPECT_FALSE(n.holding());  // NaN input counts as motion
  StandstillLatch off;        // disabled: arming does nothing
  off.arm(kAcc0, kGyro0, Eigen::Vector3d::Zero());
  EXPECT_EQ(off.state(), StandstillState::kOff);
}

// With no correlation between velocity and the rotation or gravity errors the update moves no
// manifold component, so it must equal the information form exactly: P⁺⁻¹ = P⁻¹ + HᵀH/σ², and
// x⁺ = x + P⁺ Hᵀ (0 − v)/σ². Velocity-position correlation moves the position with it.
TEST(ZeroVelocityUpdate, MatchesTheInformationForm) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Matrix<double, kStateDim, kStateDim> A;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j) A(i, j) = 0.1 * N(rng);
  StateMatrix P = A * A.transpose() + 0.01 * StateMatrix::Identity();
  for (int i = 0; i < kStateDim; ++i) {
    for (int j : {kIdxV, kIdxV + 1, kIdxV + 2}) {
      const bool manifold =
          (i >= kIdxR && i < kIdxR + 3) || (i >= kIdxRil && i < kIdxRil + 3) || i >= kIdxG;
      if (manifold) P(i, j) = P(j, i) = 0.0;
    }
  }
  NavState x;
  x.v_w = Eigen::Vector3d(0.05, -0.03, 0.02);
  x.p_w_i = Eigen::Vector3d(1.0, 2.0, 3.0);
  x.t_ns = 123;
  const double sigma = 0.01;
  Eigen::Matrix<double, 3, kStateDim> H = Eigen::Matrix<double, 3, kStateDim>::Zero();
  H.middleCols<3>(kIdxV).setIdentity();
  const StateMatrix info = P.inverse() + H.transpose() * H / (sigma * sigma);
  const StateMatrix P_expected = info.inverse();
  const StateVector dx_expected = P_expected * H.transpose() * (-x.v_w) / (sigma * sigma);

  NavState y = x;
  StateMatrix Q = P;
  fuse_zero_velocity(y, Q, sigma);
  EXPECT_EQ(y.t_ns, 123);
  EXPECT_LT((Q - P_expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((y.v_w - (x.v_w + dx_expected.segment<3>(kIdxV))).norm(), 1e-12);
  EXPECT_LT((y.p_w_i - (x.p_w_i + dx_expected.segment<3>(kIdxP))).norm(), 1e-12);
  EXPECT_GT((y.p_w_i - x.p_w_i).norm(), 1e-6);  // the position moved with the velocity
  EXPECT_LT(y.v_w.norm(), x.v_w.norm());
  EXPECT_TRUE(Q.isApprox(Q.transpose()));
}

// A tight measurement takes the velocity to zero and its variance to about σ².
TEST(ZeroVelocityUpdate, TightMeasurementZeroesTheVelocity) {
  NavState x;
  x.v_w = Eigen::Vector3d(0.2, 0.1, -0.3);
  StateMatrix P = StateMatrix::Identity();
  fuse_zero_velocity(x, P, 1e-3);
  EXPECT_LT(x.v_w.norm(), 1e-6);
  EXPECT_NEAR(P(kIdxV, kIdxV), 1e-6, 1e-9);
  EXPECT_DOUBLE_EQ(P(kIdxP, kIdxP), 1.0);  // uncorrelated: untouched
}

TEST(ZeroVelocityUpdate, NonFiniteInputChangesNothing) {
  NavState x;
  x.v_w = Eigen::Vector3d(0.1, 0.0, 0.0);
  StateMatrix P = StateMatrix::Identity();
  P(kIdxV, kIdxV) = std::numeric_limits<double>::quiet_NaN();
  const StateMatrix P0 = P;
  fuse_zero_velocity(x, P, 0.01);
  EXPECT_EQ(x.v_w, Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_TRUE(std::isnan(P(kIdxV, kIdxV)));
  EXPECT_EQ(P(kIdxP, kIdxP), P0(kIdxP, kIdxP));
  NavState y;
  y.v_w = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  StateMatrix Q = StateMatrix::Identity();
  fuse_zero_velocity(y, Q, 0.01);
  EXPECT_TRUE(Q.isIdentity(0.0));
}

}  // namespace
}  // namespace frlio::core
