// OutputFilter and the EMA cutoff formula.
#include "flight/output_filter.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace frlio::flight {
namespace {

TEST(EmaCutoff, MatchesThePaperAt200Hz) {
  // f_c = 200 / (2π) · ln(1 / 0.95) = 31.831 · 0.0512933 = 1.63271 Hz (paper: ≈ 1.6 Hz).
  EXPECT_NEAR(ema_cutoff_hz(0.05, 200.0), 1.63271, 1e-4);
  EXPECT_TRUE(std::isinf(ema_cutoff_hz(1.0, 200.0)));
  EXPECT_NEAR(ema_cutoff_hz(0.1, 200.0), 200.0 / (2 * M_PI) * std::log(1.0 / 0.9), 1e-12);
}

TEST(OutputFilter, EmaStepResponseIsGeometric) {
  // A velocity step the IMU does not explain (a correction jump: no acceleration measured) is
  // smoothed identically by the paper's EMA and the predictive filter.
  for (VelocityFilterMode mode : {VelocityFilterMode::kPaper, VelocityFilterMode::kPredictive}) {
    OutputFilter filter(0.05, PoseFilterMode::kPaper, mode);
    FlightOutput out;
    filter.apply(out, 0.005);  // initialises on zero
    out.v_i_raw = Eigen::Vector3d(1.0, -2.0, 0.5);
    for (int n = 1; n <= 40; ++n) {
      filter.apply(out, 0.005);
      const double expected = 1.0 - std::pow(0.95, n);
      EXPECT_NEAR(out.v_i.x(), expected, 1e-12);
      EXPECT_NEAR(out.v_i.y(), -2.0 * expected, 1e-12);
      EXPECT_NEAR(out.v_i.z(), 0.5 * expected, 1e-12);
    }
  }
}

TEST(OutputFilter, PredictiveVelocityHasNoLagUnderAcceleration) {
  // Constant body acceleration 2 m/s² along x, raw velocity exactly consistent with it: the
  // predictive filter follows with no lag; the paper's EMA lags by (1−α)/α samples of it.
  OutputFilter predictive(0.05, PoseFilterMode::kPredictive, VelocityFilterMode::kPredictive);
  OutputFilter paper(0.05, PoseFilterMode::kPredictive, VelocityFilterMode::kPaper);
  const double dt = 0.005, a = 2.0;
  double max_err_pred = 0, lag_paper = 0;
  for (int k = 0; k < 400; ++k) {
    FlightOutput out;
    out.v_i_raw = Eigen::Vector3d(a * k * dt, 0, 0);
    out.a_i_raw = Eigen::Vector3d(a, 0, 0);
    out.p_w_i_raw = Eigen::Vector3d(0.5 * a * (k * dt) * (k * dt), 0, 0);
    FlightOutput out_paper = out;
    predictive.apply(out, dt);
    paper.apply(out_paper, dt);
    max_err_pred = std::max(max_err_pred, (out.v_i - out.v_i_raw).norm());
    lag_paper = (out_paper.v_i - out_paper.v_i_raw).norm();
  }
  EXPECT_LT(max_err_pred, 1e-9);
  EXPECT_NEAR(lag_paper, 19 * a * dt, 1e-3);  // 0.19 m/s behind
}

TEST(OutputFilter, PredictiveVelocityFollowsBodyRotation) {
  // Constant world velocity seen from a body yawing at 1 rad/s: v_i rotates (dv_i/dt = −ω × v_i
  // with no acceleration). The paper's EMA lags the rotating vector; the prediction follows it.
  OutputFilter predictive(0.05, PoseFilterMode::kPredictive, VelocityFilterMode::kPredictive);
  OutputFilter paper(0.05, PoseFilterMode::kPredictive, VelocityFilterMode::kPaper);
  const double dt = 0.005, yaw_rate = 1.0;
  const Eigen::Vector3d v_w(1.5, 0, 0);
  double max_err_pred = 0, max_err_paper = 0;
  for (int k = 0; k < 800; ++k) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(yaw_rate * k * dt, Eigen::Vector3d::UnitZ()).matrix();
    FlightOutput out;
    out.v_i_raw = R.transpose() * v_w;
    out.omega_i_raw = Eigen::Vector3d(0, 0, yaw_rate);
    out.q_w_i_raw = Eigen::Quaterniond(R);
    FlightOutput out_paper = out;
    predictive.apply(out, dt);
    paper.apply(out_paper, dt);
    if (k > 200) {
      max_err_pred = std::max(max_err_pred, (out.v_i - out.v_i_raw).norm());
      max_err_paper = std::max(max_err_paper, (out_paper.v_i - out_paper.v_i_raw).norm());
    }
  }
  EXPECT_LT(max_err_pred, 2e-3);  // first-order prediction: O(ω²|v|dt/α)
  EXPECT_GT(max_err_paper, 0.1);  // ≈ |v| · ω · 95 ms
}

TEST(OutputFilter, AlphaOnePassesThrough) {
  for (PoseFilterMode mode : {PoseFilterMode::kPaper, PoseFilterMode::kPredictive}) {
    OutputFilter filter(1.0, mode);
    FlightOutput out;
    for (int k = 0; k < 10; ++k) {
      out.p_w_i_raw = Eigen::Vector3d(k, 2.0 * k, -k);
      out.q_w_i_raw = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()));
      out.v_i_raw = Eigen::Vector3d(0.3 * k, 0, 1);
      out.omega_i_raw = Eigen::Vector3d(0, 0.2 * k, 0);
      filter.apply(out, 0.005);
      EXPECT_NEAR((out.p_w_i - out.p_w_i_raw).norm(), 0.0, 1e-12);
      EXPECT_NEAR(out.q_w_i.angularDistance(out.q_w_i_raw), 0.0, 1e-9);
      EXPECT_NEAR((out.v_i - out.v_i_raw).norm(), 0.0, 1e-12);
      EXPECT_NEAR((out.omega_i - out.omega_i_raw).norm(), 0.0, 1e-12);
    }
  }
}

TEST(OutputFilter, SlerpOrientationConvergesGeometrically) {
  OutputFilter filter(0.1, PoseFilterMode::kPaper);
  FlightOutput out;
  filter.apply(out, 0.005);
  out.q_w_i_raw = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  for (int n = 1; n <= 20; ++n) {
    filter.apply(out, 0.005);
    // SLERP by α of the remaining angle each step: remaining = 0.5 · 0.9^n.
    EXPECT_NEAR(out.q_w_i.angularDistance(out.q_w_i_raw), 0.5 * std::pow(0.9, n), 1e-9);
  }
}

TEST(OutputFilter, PredictiveModeHasNoLagInSteadyMotion) {
  // Constant body velocity and yaw rate, exactly consistent raw poses: the predictive filter
  // tracks them with no lag, the paper's SLERP lags.
  OutputFilter predictive(0.05, PoseFilterMode::kPredictive);
  OutputFilter paper(0.05, PoseFilterMode::kPaper);
  const double dt = 0.005, yaw_rate = 0.5;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double max_err_pred = 0, final_lag_paper = 0;
  for (int k = 0; k < 400; ++k) {
    const double yaw = yaw_rate * k * dt;
    FlightOutput out;
    out.q_w_i_raw = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    out.v_i_raw = Eigen::Vector3d(1.0, 0, 0);
    out.omega_i_raw = Eigen::Vector3d(0, 0, yaw_rate);
    if (k > 0) {
      // Exact circular motion increment for body velocity (1,0,0) at yaw rate ω.
      const double y0 = yaw_rate * (k - 1) * dt;
      p +=
          Eigen::Vector3d(std::sin(yaw) - std::sin(y0), std::cos(y0) - std::cos(yaw), 0) / yaw_rate;
    }
    out.p_w_i_raw = p;
    FlightOutput out_paper = out;
    predictive.apply(out, dt);
    paper.apply(out_paper, dt);
    if (k > 0) {
      max_err_pred = std::max(max_err_pred, (out.p_w_i - out.p_w_i_raw).norm());
      max_err_pred = std::max(max_err_pred, out.q_w_i.angularDistance(out.q_w_i_raw));
    }
    final_lag_paper = out_paper.q_w_i.angularDistance(out_paper.q_w_i_raw);
  }
  EXPECT_LT(max_err_pred, 1e-4);
  // The paper's filter lags by ≈ (1−α)/α samples of rotation: 19 · 0.5 · 0.005 ≈ 0.0475 rad.
  EXPECT_NEAR(final_lag_paper, 19 * yaw_rate * dt, 2e-3);
}

TEST(OutputFilter, RawPositionPassesCorrectionStepsWhileOrientationIsFiltered) {
  // A 5 mm position step and a 0.01 rad attitude step that the rates do not explain: with
  // position_filter raw the position takes the step at once, the predictive one converges
  // geometrically; the orientation is SLERPed by α in both.
  OutputFilter raw(0.05, PoseFilterMode::kPredictive, VelocityFilterMode::kPredictive,
                   PositionFilterMode::kRaw);
  OutputFilter smoothed(0.05, PoseFilterMode::kPredictive, VelocityFilterMode::kPredictive,
                        PositionFilterMode::kPredictive);
  FlightOutput out;
  FlightOutput out_smoothed = out;
  raw.apply(out, 0.005);
  smoothed.apply(out_smoothed, 0.005);
  out.p_w_i_raw = Eigen::Vector3d(0.005, 0, 0);
  out.q_w_i_raw = Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  out_smoothed.p_w_i_raw = out.p_w_i_raw;
  out_smoothed.q_w_i_raw = out.q_w_i_raw;
  raw.apply(out, 0.005);
  smoothed.apply(out_smoothed, 0.005);
  EXPECT_NEAR((out.p_w_i - out.p_w_i_raw).norm(), 0.0, 1e-15);
  EXPECT_NEAR((out_smoothed.p_w_i - out_smoothed.p_w_i_raw).norm(), 0.95 * 0.005, 1e-12);
  EXPECT_NEAR(out.q_w_i.angularDistance(out.q_w_i_raw), 0.95 * 0.01, 1e-9);
  EXPECT_NEAR(out_smoothed.q_w_i.angularDistance(out_smoothed.q_w_i_raw), 0.95 * 0.01, 1e-9);
}

}  // namespace
}  // namespace frlio::flight
