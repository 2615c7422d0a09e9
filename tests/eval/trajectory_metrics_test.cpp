// ATE and RPE on crafted trajectories with hand-derived answers.
#include "eval/trajectory_metrics.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;
using testing::pose;
using testing::yaw;

TEST(Ate, KnownNoiseGivesKnownRmse) {
  // Errors alternate (±3, ±4, 0) cm → |e| = 5 cm everywhere; plus one 13 cm (5, 12, 0) outlier.
  std::vector<PoseSample> gt, est;
  for (int k = 0; k < 100; ++k) {
    gt.push_back(pose(k * 0.01, {k * 0.1, 0, 1}));
    const double s = (k % 2 == 0) ? 1.0 : -1.0;
    est.push_back(pose(k * 0.01, gt.back().p_w_b + Eigen::Vector3d(0.03 * s, 0.04 * s, 0)));
  }
  est[7].p_w_b = gt[7].p_w_b + Eigen::Vector3d(0.05, 0.12, 0);
  const AteResult ate = compute_ate(est, gt);
  // RMSE = sqrt((99·0.05² + 0.13²)/100).
  EXPECT_NEAR(ate.translation_m.rmse, std::sqrt((99 * 0.0025 + 0.0169) / 100), 1e-12);
  EXPECT_NEAR(ate.translation_m.median, 0.05, 1e-12);
  EXPECT_NEAR(ate.translation_m.max, 0.13, 1e-12);
  EXPECT_NEAR(ate.translation_m.mean, (99 * 0.05 + 0.13) / 100, 1e-12);
  EXPECT_NEAR(ate.rotation_deg.max, 0.0, 1e-12);
}

TEST(Ate, RotationErrorIsTheRelativeAngle) {
  const std::vector<PoseSample> gt = {pose(0, {0, 0, 0}, yaw(0.3))};
  const std::vector<PoseSample> est = {pose(0, {0, 0, 0}, yaw(0.3 + M_PI / 36))};  // +5°
  EXPECT_NEAR(compute_ate(est, gt).rotation_deg.rmse, 5.0, 1e-10);
  EXPECT_NEAR(rotation_angle_deg(yaw(M_PI)), 180.0, 1e-10);
}

TEST(Tilt, IsTheRollPitchErrorAndIgnoresAHeadingOffset) {
  std::vector<PoseSample> gt, yawed, tilted;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * k;
    const Eigen::Quaterniond q = yaw(0.3 * t) * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                    0.2 * std::sin(t), Eigen::Vector3d::UnitX()));
    gt.push_back(pose(t, Eigen::Vector3d(t, 0, 1), q));
    // A world frame turned about z, and shifted: no tilt.
    yawed.push_back(pose(t, Eigen::Vector3d(5, t, 0), yaw(1.2) * q));
    // A world frame tilted by 10 mrad about a horizontal axis.
    tilted.push_back(
        pose(t, gt.back().p_w_b,
             Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d(0.6, 0.8, 0))) * q));
  }
  const ErrorStats none = compute_tilt_deg(yawed, gt);
  EXPECT_LT(none.max, 1e-6);
  const ErrorStats ten = compute_tilt_deg(tilted, gt);
  EXPECT_NEAR(ten.rmse, 0.01 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(ten.min, 0.01 * 180.0 / M_PI, 1e-9);
  EXPECT_THROW((void)compute_tilt_deg(std::span<const PoseSample>(tilted).first(3), gt),
               std::invalid_argument);
}

TEST(Rpe, ScaleDriftGivesConstantRelativeError) {
  // gt moves 1 m/s along x; the estimate 1.02 m/s: over Δ = 1 s every pair is 2 cm off.
  std::vector<PoseSample> gt, est;
  for (int k = 0; k <= 2000; ++k) {  // 200 Hz, 10 s
    const double t = k * 0.005;
    gt.push_back(pose(t, {t, 0, 0}));
    est.push_back(pose(t, {1.02 * t, 0, 0}));
  }
  const RpeResult consecutive = compute_rpe(est, gt, {1.0, -1, false});
  EXPECT_EQ(consecutive.translation_m.count, 10u);  // (0,1), (1,2), ..., (9,10)
  EXPECT_NEAR(consecutive.translation_m.rmse, 0.02, 1e-12);
  EXPECT_NEAR(consecutive.translation_m.max, 0.02, 1e-12);
  const RpeResult all = compute_rpe(est, gt, {1.0, -1, true});
  EXPECT_EQ(all.translation_m.count, 2001u - 200u);
  EXPECT_NEAR(all.translation_m.rmse, 0.02, 1e-12);
  const RpeResult half = compute_rpe(est, gt, {0.5, -1, false});
  EXPECT_EQ(half.translation_m.count, 20u);
  EXPECT_NEAR(half.translation_m.mean, 0.01, 1e-12);
}

TEST(Rpe, YawDriftMatchesEvoDefinition) {
  // gt: identity attitude, p = (t, 0, 0). est: same positions, attitude yaw(θ t), θ = 1°/s.
  // E_ij = (Q_i⁻¹Q_j)⁻¹(P_i⁻¹P_j): rot = yaw(θΔ) → 1°; trans = yaw(−θ t_i)(Δ,0,0) − (Δ,0,0),
  // |trans| = 2 Δ sin(θ t_i / 2).
  const double theta = M_PI / 180.0;
  std::vector<PoseSample> gt, est;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 0.01;
    gt.push_back(pose(t, {t, 0, 0}));
    est.push_back(pose(t, {t, 0, 0}, yaw(theta * t)));
  }
  const RpeResult r = compute_rpe(est, gt, {1.0, -1, false});
  ASSERT_EQ(r.translation_error_m.size(), 10u);
  for (size_t k = 0; k < r.t_ns.size(); ++k) {
    const double ti = static_cast<double>(r.t_ns[k]) * 1e-9;
    EXPECT_NEAR(r.rotation_error_deg[k], 1.0, 1e-9);
    EXPECT_NEAR(r.translation_error_m[k], 2.0 * std::sin(theta * ti / 2.0), 1e-12);
  }
}

TEST(Rpe, RigidAlignmentDoesNotChangeRpe) {
  std::vector<PoseSample> gt, est, moved;
  const Eigen::Quaterniond q = yaw(1.0);
  for (int k = 0; k <= 500; ++k) {
    const double t = k * 0.01;
    gt.push_back(pose(t, {std::sin(t), std::cos(2 * t), t}, yaw(0.3 * t)));
    est.push_back(pose(t, gt.back().p_w_b * 1.01, yaw(0.31 * t)));
    moved.push_back(pose(t, q * est.back().p_w_b + Eigen::Vector3d(3, 2, 1), q * est.back().q_w_b));
  }
  const RpeResult a = compute_rpe(est, gt, {1.0, -1, true});
  const RpeResult b = compute_rpe(moved, gt, {1.0, -1, true});
  EXPECT_NEAR(a.translation_m.rmse, b.translation_m.rmse, 1e-12);
  EXPECT_NEAR(a.rotation_deg.rmse, b.rotation_deg.rmse, 1e-9);
}

TEST(Rpe, PairsAcrossAGapAreSkipped) {
  // Stamps 0..2 s and 4..6 s at 10 Hz: no pose near t_i + 1 s for t_i in (1.1, 3).
  std::vector<PoseSample> gt, est;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.1;
    if (t > 2.05 && t < 3.95) continue;
    gt.push_back(pose(t, {t, 0, 0}));
    est.push_back(pose(t, {t, 0, 0}));
  }
  const RpeResult r = compute_rpe(est, gt, {1.0, -1, false});
  // (0,1), (1,2), then 2 → 3 has no partner; restart at 4: (4,5), (5,6).
  EXPECT_EQ(r.translation_m.count, 4u);
}

}  // namespace
}  // namespace frlio::eval
