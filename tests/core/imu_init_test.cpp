// Static initialisation: gravity levelling, motion refusal, unit detection.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/imu_init.hpp"
#include "core/so3.hpp"

namespace frlio::core {
namespace {

constexpr double kG = 9.80665;

std::vector<ImuSample> static_window(const Eigen::Matrix3d& R_w_i, double unit_scale, int n,
                                     uint64_t seed, double gyro_noise = 0.002,
                                     double acc_noise = 0.01) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<ImuSample> out;
  const Eigen::Vector3d f_i = R_w_i.transpose() * Eigen::Vector3d(0, 0, kG);
  for (int i = 0; i < n; ++i) {
    ImuSample s;
    s.t_ns = 1'000'000'000 + int64_t(i) * 5'000'000;
    s.gyro_rad_s = Eigen::Vector3d(0.003, -0.002, 0.001) +
                   gyro_noise * Eigen::Vector3d(N(rng), N(rng), N(rng));
    s.acc_raw = (f_i + acc_noise * Eigen::Vector3d(N(rng), N(rng), N(rng))) / unit_scale;
    out.push_back(s);
  }
  return out;
}

TEST(ImuInit, LevelsTiltedImuWithZeroYaw) {
  // Roll 0.3, pitch −0.2, yaw 0 (ZYX).
  const Eigen::Matrix3d R_true =
      so3::exp(Eigen::Vector3d(0, -0.2, 0)) * so3::exp(Eigen::Vector3d(0.3, 0, 0));
  const auto w = static_window(R_true, 1.0, 240, 1, 0.0, 0.0);
  const InitResult r = static_init(w, InitParams{}, ExtrinsicParams{});
  ASSERT_EQ(r.outcome, InitOutcome::kOk);
  EXPECT_LT((r.state.R_w_i - R_true).norm(), 1e-12);
  EXPECT_LT((r.state.g_w - Eigen::Vector3d(0, 0, -kG)).norm(), 1e-12);
  EXPECT_LT((r.state.b_g - Eigen::Vector3d(0.003, -0.002, 0.001)).norm(), 1e-15);
  EXPECT_EQ(r.state.t_ns, w.back().t_ns);
  // Specific force maps to +z: the static IMU cancels gravity in the world frame.
  const Eigen::Vector3d f_w = r.state.R_w_i * r.normaliser.to_m_s2(r.stats.mean_acc_raw);
  EXPECT_LT((f_w + r.state.g_w).norm(), 1e-12);
}

TEST(ImuInit, UpsideDownAndXUpMountsLevel) {
  for (const Eigen::Vector3d& rv : {Eigen::Vector3d(M_PI, 0, 0), Eigen::Vector3d(0, -M_PI / 2, 0),
                                    Eigen::Vector3d(0, M_PI / 2 - 1e-3, 0)}) {
    const Eigen::Matrix3d R = so3::exp(rv);
    const InitResult r = static_init(static_window(R, 1.0, 240, 2, 0, 0), InitParams{}, {});
    ASSERT_EQ(r.outcome, InitOutcome::kOk);
    // Level: the body's measured up direction maps to world +z.
    EXPECT_LT(
        (r.state.R_w_i * (R.transpose() * Eigen::Vector3d::UnitZ()) - Eigen::Vector3d::UnitZ())
            .norm(),
        1e-9);
  }
}

TEST(ImuInit, WithoutAlignmentKeepsImuFrameAsFastLio) {
  const Eigen::Matrix3d R = so3::exp(Eigen::Vector3d(0.1, 0.2, 0));
  InitParams p;
  p.gravity_align = false;
  const InitResult r = static_init(static_window(R, 1.0, 240, 3, 0, 0), p, {});
  ASSERT_EQ(r.outcome, InitOutcome::kOk);
  EXPECT_TRUE(r.state.R_w_i.isIdentity(0));
  EXPECT_LT((r.state.g_w - R.transpose() * Eigen::Vector3d(0, 0, -kG)).norm(), 1e-12);
}

TEST(ImuInit, GUnitsAndMetresPerSecondSquaredGiveTheSameState) {
  const Eigen::Matrix3d R = so3::exp(Eigen::Vector3d(0.05, -0.1, 0));
  const InitResult rg = static_init(static_window(R, kG, 240, 4), InitParams{}, {});
  const InitResult rm = static_init(static_window(R, 1.0, 240, 4), InitParams{}, {});
  ASSERT_EQ(rg.outcome, InitOutcome::kOk);
  ASSERT_EQ(rm.outcome, InitOutcome::kOk);
  EXPECT_EQ(rg.normaliser.unit(), AccelerationUnit::kG);
  EXPECT_EQ(rm.normaliser.unit(), AccelerationUnit::kMetersPerSecond2);
  EXPECT_LT((rg.state.R_w_i - rm.state.R_w_i).norm(), 1e-13);
  EXPECT_NEAR(rg.normaliser.scale() / rm.normaliser.scale(), kG, 1e-12);
}

TEST(ImuInit, RefusesMotionDuringInit) {
  // Rotating: gyro mean far above any bias.
  auto w = static_window(Eigen::Matrix3d::Identity(), 1.0, 240, 5);
  for (auto& s : w) s.gyro_rad_s.z() += 0.5;
  EXPECT_EQ(static_init(w, InitParams{}, {}).outcome, InitOutcome::kMoving);
  // Shaken: a 1 Hz sway of 2 m/s² (±5 cm) — slow enough to be handling, not vibration.
  constexpr double kTwoPi = 6.283185307179586;
  w = static_window(Eigen::Matrix3d::Identity(), 1.0, 240, 6);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i].acc_raw.x() += 2.0 * std::sin(kTwoPi * 1.0 * 0.005 * double(i));
  const InitResult r = static_init(w, InitParams{}, {});
  EXPECT_EQ(r.outcome, InitOutcome::kMoving);
  EXPECT_GT(r.stats.acc_std_ratio, InitParams{}.max_acc_std_ratio);
  // Rocking: a zero-mean 0.8 Hz rotation of 0.3 rad/s.
  w = static_window(Eigen::Matrix3d::Identity(), 1.0, 240, 7);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i].gyro_rad_s.y() += 0.3 * std::sin(kTwoPi * 0.8 * 0.005 * double(i));
  EXPECT_EQ(static_init(w, InitParams{}, {}).outcome, InitOutcome::kMoving);
}

TEST(ImuInit, AcceptsRotorVibrationOnAStillAirframe) {
  // Rotor harmonics at 150 and 170 Hz sampled at 200 Hz (aliased to 50 and 30 Hz): a sample-wise
  // spread of 2.1 m/s² and 0.035 rad/s, which 0.1 s block means average out (init.motion_block_s).
  constexpr double kTwoPi = 6.283185307179586;
  auto w = static_window(Eigen::Matrix3d::Identity(), 1.0, 240, 11);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double t = 0.005 * double(i);
    w[i].acc_raw.z() += 3.0 * std::sin(kTwoPi * 150.0 * t + 0.3);
    w[i].gyro_rad_s.x() += 0.05 * std::sin(kTwoPi * 170.0 * t + 0.1);
  }
  const InitResult r = static_init(w, InitParams{}, {});
  EXPECT_EQ(r.outcome, InitOutcome::kOk);
  EXPECT_LT(r.stats.acc_std_ratio, 0.01);
  // The same window judged sample by sample (blocks of one sample) is refused as motion.
  InitParams per_sample;
  per_sample.motion_block_s = 1e-9;
  EXPECT_EQ(static_init(w, per_sample, {}).outcome, InitOutcome::kMoving);
}

TEST(ImuInit, NotEnoughDataAndImplausibleAccel) {
  auto w = static_window(Eigen::Matrix3d::Identity(), 1.0, 100, 8);  // 0.5 s < 1 s
  EXPECT_EQ(static_init(w, InitParams{}, {}).outcome, InitOutcome::kNotEnoughData);
  EXPECT_EQ(static_init({}, InitParams{}, {}).outcome, InitOutcome::kNotEnoughData);
  w = static_window(Eigen::Matrix3d::Identity(), 1.0, 240, 9);
  for (auto& s : w) s.acc_raw *= 0.25;  // 2.45 m/s² "at rest": neither g nor m/s²
  EXPECT_EQ(static_init(w, InitParams{}, {}).outcome, InitOutcome::kBadAccel);
  InitParams declared;
  declared.acc_unit = AccelerationUnit::kG;  // m/s² data declared as g: 9.8 g at rest
  EXPECT_EQ(
      static_init(static_window(Eigen::Matrix3d::Identity(), 1.0, 240, 10), declared, {}).outcome,
      InitOutcome::kBadAccel);
}

}  // namespace
}  // namespace frlio::core
