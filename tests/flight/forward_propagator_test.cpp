// ForwardPropagator on analytic IMU cases, the anchor guard, chaining, health and bad input.
#include "flight/forward_propagator.hpp"

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/so3.hpp"

namespace frlio::flight {
namespace {

constexpr double kG = 9.80665;
constexpr int64_t kPeriodNs = 5'000'000;  // 200 Hz

core::NavState anchor_at(int64_t t_ns) {
  core::NavState x;
  x.t_ns = t_ns;
  x.g_w = Eigen::Vector3d(0, 0, -kG);
  return x;
}

core::StateMatrix small_covariance() {
  return core::StateMatrix::Identity() * 1e-6;
}

FlightParams params_for(PropagationMode mode) {
  FlightParams p;
  p.propagation = mode;
  p.alpha = 1.0;  // analytic checks on the raw = filtered values
  return p;
}

core::ImuSample sample(int64_t t_ns, const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc) {
  core::ImuSample s;
  s.t_ns = t_ns;
  s.gyro_rad_s = gyro;
  s.acc_raw = acc;
  return s;
}

class BothModes : public ::testing::TestWithParam<PropagationMode> {};

TEST_P(BothModes, ConstantVelocityIsExact) {
  ForwardPropagator prop(params_for(GetParam()), {});
  core::NavState x = anchor_at(0);
  x.v_w = Eigen::Vector3d(1.0, -0.5, 0.25);
  prop.set_anchor(x, small_covariance(), core::AccelNormaliser());
  const Eigen::Vector3d f_hover(0, 0, kG);  // specific force of unaccelerated flight
  for (int k = 1; k <= 80; ++k) {
    auto out = prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), f_hover));
    ASSERT_TRUE(out);
    const double t = k * kPeriodNs * 1e-9;
    EXPECT_NEAR((out->p_w_i_raw - x.v_w * t).norm(), 0.0, 1e-12);
    EXPECT_NEAR((out->v_w_raw - x.v_w).norm(), 0.0, 1e-12);
    EXPECT_NEAR((out->v_i_raw - x.v_w).norm(), 0.0, 1e-12);  // R = I: body = world
  }
}

TEST_P(BothModes, ConstantAccelerationGivesHalfATSquared) {
  ForwardPropagator prop(params_for(GetParam()), {});
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  const Eigen::Vector3d a_w(0.5, -0.2, 0.1);
  const Eigen::Vector3d f = a_w + Eigen::Vector3d(0, 0, kG);  // R = I
  for (int k = 1; k <= 60; ++k) {                             // 0.3 s, below the chaining age
    auto out = prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), f));
    ASSERT_TRUE(out);
    const double t = k * kPeriodNs * 1e-9;
    EXPECT_NEAR((out->p_w_i_raw - 0.5 * a_w * t * t).norm(), 0.0, 1e-10);
    EXPECT_NEAR((out->v_w_raw - a_w * t).norm(), 0.0, 1e-10);
  }
}

TEST_P(BothModes, PureRotationEqualsExpOmegaT) {
  ForwardPropagator prop(params_for(GetParam()), {});
  core::NavState x = anchor_at(0);
  x.b_g = Eigen::Vector3d(0.01, -0.02, 0.005);
  prop.set_anchor(x, small_covariance(), core::AccelNormaliser());
  const Eigen::Vector3d omega(0.0, 0.0, 1.2);  // about gravity: specific force stays (0,0,g)
  for (int k = 1; k <= 90; ++k) {
    auto out = prop.on_imu(sample(k * kPeriodNs, omega + x.b_g, Eigen::Vector3d(0, 0, kG)));
    ASSERT_TRUE(out);
    const double t = k * kPeriodNs * 1e-9;
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(omega.z() * t, Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(out->q_w_i_raw.angularDistance(expected), 0.0, 1e-9);
    EXPECT_NEAR((out->omega_i_raw - omega).norm(), 0.0, 1e-12);  // ω_m − b_g
    EXPECT_NEAR(out->p_w_i_raw.norm(), 0.0, 1e-9);
  }
}

TEST_P(BothModes, HoverStaysPutAndCovarianceGrows) {
  ForwardPropagator prop(params_for(GetParam()), {});
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  double prev_var = 0;
  for (int k = 1; k <= 400; ++k) {
    auto out =
        prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)));
    ASSERT_TRUE(out);
    EXPECT_NEAR(out->p_w_i_raw.norm(), 0.0, 1e-9);
    const double var = out->pose_covariance.trace();
    if (k % 50 == 0) {  // IMU-only: position/attitude uncertainty must grow
      EXPECT_GT(var, prev_var);
      prev_var = var;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, BothModes,
                         ::testing::Values(PropagationMode::kSingleStep,
                                           PropagationMode::kIntegrated));

TEST(ForwardPropagator, NoOutputBeforeTheFirstAnchor) {
  ForwardPropagator prop(params_for(PropagationMode::kIntegrated), {});
  EXPECT_FALSE(prop.on_imu(sample(kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG))));
  EXPECT_EQ(prop.counters().dropped_before_anchor, 1u);
}

TEST(ForwardPropagator, GuardKeepsPoseButRefreshesBiasesAndGravity) {
  for (PropagationMode mode : {PropagationMode::kSingleStep, PropagationMode::kIntegrated}) {
    ForwardPropagator prop(params_for(mode), {});
    core::NavState newer = anchor_at(1'000'000'000);
    newer.p_w_i = Eigen::Vector3d(1, 2, 3);
    ASSERT_TRUE(prop.set_anchor(newer, small_covariance(), core::AccelNormaliser()).pose_taken);
    core::NavState older = anchor_at(900'000'000);
    older.p_w_i = Eigen::Vector3d(-5, -5, -5);
    older.b_g = Eigen::Vector3d(0.1, 0.2, 0.3);
    older.b_a = Eigen::Vector3d(0.01, 0.02, 0.03);
    older.g_w = Eigen::Vector3d(0.01, 0, -kG);
    const AnchorDecision d = prop.set_anchor(older, small_covariance(), core::AccelNormaliser());
    EXPECT_FALSE(d.pose_taken);
    EXPECT_EQ(prop.anchor().t_ns, newer.t_ns);
    EXPECT_EQ(prop.anchor().p_w_i, newer.p_w_i);
    EXPECT_EQ(prop.anchor().b_g, older.b_g);
    EXPECT_EQ(prop.anchor().b_a, older.b_a);
    EXPECT_EQ(prop.anchor().g_w, older.g_w);
    EXPECT_EQ(prop.counters().anchors_guarded, 1u);
  }
}

TEST(ForwardPropagator, SingleStepChainsAfterHalfASecond) {
  ForwardPropagator prop(params_for(PropagationMode::kSingleStep), {});
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  int64_t last_t = 0;
  for (int k = 1; k <= 300; ++k) {  // 1.5 s of LiDAR silence
    auto out =
        prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)));
    ASSERT_TRUE(out);  // continuous output
    EXPECT_GT(out->t_ns, last_t);
    last_t = out->t_ns;
  }
  EXPECT_GE(prop.counters().chains, 2u);
  EXPECT_GT(prop.anchor().t_ns, 1'000'000'000);  // the anchor moved forward by chaining
  // A late IESKF result from before the chained anchor cannot pull the output back.
  core::NavState late = anchor_at(100'000'000);
  late.p_w_i = Eigen::Vector3d(3, 0, 0);
  EXPECT_FALSE(prop.set_anchor(late, small_covariance(), core::AccelNormaliser()).pose_taken);
}

TEST(ForwardPropagator, IntegratedReintegratesSamplesAfterALateAnchor) {
  // The anchor for t = 0.1 s arrives only after samples up to 0.2 s were seen: the output at 0.2 s
  // must equal the output of a propagator that got the anchor on time.
  const Eigen::Vector3d gyro(0.1, -0.3, 0.7), acc(0.4, 0.2, kG + 0.3);
  ForwardPropagator on_time(params_for(PropagationMode::kIntegrated), {});
  ForwardPropagator late(params_for(PropagationMode::kIntegrated), {});
  core::NavState x = anchor_at(100'000'000);
  x.v_w = Eigen::Vector3d(0.5, 0, 0);
  std::optional<FlightOutput> a, b;
  for (int k = 0; k <= 40; ++k) {
    const core::ImuSample s = sample(k * kPeriodNs, gyro, acc);
    if (k == 20) on_time.set_anchor(x, small_covariance(), core::AccelNormaliser());
    a = on_time.on_imu(s);
    b = late.on_imu(s);
  }
  late.set_anchor(x, small_covariance(), core::AccelNormaliser());
  b = late.on_imu(sample(41 * kPeriodNs, gyro, acc));
  a = on_time.on_imu(sample(41 * kPeriodNs, gyro, acc));
  ASSERT_TRUE(a && b);
  EXPECT_NEAR((a->p_w_i_raw - b->p_w_i_raw).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a->v_w_raw - b->v_w_raw).norm(), 0.0, 1e-12);
  EXPECT_NEAR(a->q_w_i_raw.angularDistance(b->q_w_i_raw), 0.0, 1e-12);
}

TEST(ForwardPropagator, HealthGoesCorrectedImuOnlyInvalid) {
  FlightParams p = params_for(PropagationMode::kIntegrated);
  p.corrected_max_age_s = 0.25;
  p.imu_only_horizon_s = 1.0;
  ForwardPropagator prop(p, {});
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  for (int k = 1; k <= 300; ++k) {
    auto out =
        prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)));
    ASSERT_TRUE(out);
    const double age = k * 0.005;
    EXPECT_NEAR(out->correction_age_s, age, 1e-9);
    if (age <= 0.25) {
      EXPECT_EQ(out->health, Health::kCorrected);
    } else if (age <= 1.0) {
      EXPECT_EQ(out->health, Health::kImuOnly);
      EXPECT_EQ(out->imu_only_since_ns, 250'000'000);
    } else {
      EXPECT_EQ(out->health, Health::kInvalid);
    }
  }
  // 0.25 s corrected, 0.75 s imu_only, the rest invalid; the counters agree.
  const auto& by_health = prop.counters().outputs_by_health;
  EXPECT_EQ(by_health[static_cast<int>(Health::kCorrected)], 50u);
  EXPECT_EQ(by_health[static_cast<int>(Health::kImuOnly)], 150u);
  EXPECT_EQ(by_health[static_cast<int>(Health::kInvalid)], 100u);
  EXPECT_EQ(by_health[static_cast<int>(Health::kDegraded)], 0u);
  // A correction brings it back.
  prop.set_anchor(anchor_at(300 * kPeriodNs), small_covariance(), core::AccelNormaliser());
  auto out =
      prop.on_imu(sample(301 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)));
  ASSERT_TRUE(out);
  EXPECT_EQ(out->health, Health::kCorrected);
}

TEST(ForwardPropagator, DegradedAnchorIsReportedUntilAHealthyOneAndAgesLikeAnyOther) {
  FlightParams p = params_for(PropagationMode::kIntegrated);
  p.corrected_max_age_s = 0.25;
  p.imu_only_horizon_s = 1.0;
  ForwardPropagator prop(p, {});
  const Eigen::Vector3d f_hover(0, 0, kG);
  auto step = [&](int k) {
    auto out = prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), f_hover));
    EXPECT_TRUE(out);
    return out ? out->health : Health::kInvalid;
  };
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser(), /*degraded=*/true);
  for (int k = 1; k <= 20; ++k) EXPECT_EQ(step(k), Health::kDegraded) << k;
  // A healthy correction clears it; a degraded one sets it again.
  prop.set_anchor(anchor_at(20 * kPeriodNs), small_covariance(), core::AccelNormaliser(), false);
  EXPECT_EQ(step(21), Health::kCorrected);
  prop.set_anchor(anchor_at(21 * kPeriodNs), small_covariance(), core::AccelNormaliser(), true);
  EXPECT_EQ(step(22), Health::kDegraded);
  // An older (guarded) healthy result does not clear the flag of the newer degraded anchor.
  prop.set_anchor(anchor_at(10 * kPeriodNs), small_covariance(), core::AccelNormaliser(), false);
  EXPECT_EQ(step(23), Health::kDegraded);
  // Without corrections it ages into imu_only and invalid like a healthy anchor.
  for (int k = 24; k <= 21 + 50; ++k) EXPECT_EQ(step(k), Health::kDegraded) << k;
  EXPECT_EQ(step(21 + 51), Health::kImuOnly);
  for (int k = 21 + 52; k <= 21 + 200; ++k) step(k);
  EXPECT_EQ(step(21 + 201), Health::kInvalid);
  EXPECT_EQ(to_string(Health::kDegraded), "degraded");
}

TEST(ForwardPropagator, LargeAnchorJumpBumpsResetCounter) {
  ForwardPropagator prop(params_for(PropagationMode::kIntegrated), {});
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  for (int k = 1; k <= 20; ++k)
    prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)));
  core::NavState small_fix = anchor_at(10 * kPeriodNs);
  small_fix.p_w_i = Eigen::Vector3d(0.01, 0, 0);
  EXPECT_FALSE(prop.set_anchor(small_fix, small_covariance(), core::AccelNormaliser()).reset);
  core::NavState jump = anchor_at(15 * kPeriodNs);
  jump.p_w_i = Eigen::Vector3d(2.0, 0, 0);
  EXPECT_TRUE(prop.set_anchor(jump, small_covariance(), core::AccelNormaliser()).reset);
  auto out =
      prop.on_imu(sample(21 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)));
  ASSERT_TRUE(out);
  EXPECT_EQ(out->reset_counter, 1u);
}

// Hover with corrections every 0.1 s, then `gap_s` without any, then a correction 10 cm away.
// Returns the distance of the published (filtered) position from the raw one `samples_after`
// samples after that correction, and the reset counter then.
std::pair<double, uint32_t> offset_after_dropout(bool snap, double gap_s, int samples_after) {
  FlightParams p;  // the defaults: α = 0.05, predictive filters
  p.position_filter = PositionFilterMode::kPredictive;  // the smoothing the snap bypasses
  if (!snap) p.snap_after_gap_s = 0.0;
  ForwardPropagator prop(p, {});
  const Eigen::Vector3d f_hover(0, 0, kG);
  int k = 0;
  auto run_until = [&](int last) {
    std::optional<FlightOutput> out;
    for (; k <= last; ++k)
      out = prop.on_imu(sample(k * kPeriodNs, Eigen::Vector3d::Zero(), f_hover));
    return out;
  };
  for (int scan = 0; scan < 10; ++scan) {
    prop.set_anchor(anchor_at(scan * 20 * kPeriodNs), small_covariance(), core::AccelNormaliser());
    run_until(scan * 20 + 19);
  }
  const int gap_samples = static_cast<int>(gap_s / 0.005);
  run_until(k + gap_samples);
  core::NavState fix = anchor_at((k - 1) * kPeriodNs);
  fix.p_w_i = Eigen::Vector3d(0.1, 0, 0);
  prop.set_anchor(fix, small_covariance(), core::AccelNormaliser());
  const std::optional<FlightOutput> out = run_until(k + samples_after - 1);
  return {(out->p_w_i - out->p_w_i_raw).norm(), out->reset_counter};
}

TEST(ForwardPropagator, FirstCorrectionAfterADropoutIsPublishedAtOnce) {
  // After 1.5 s of dead reckoning the first correction is passed through: the very next output is
  // on the estimator's state (and flagged by the reset counter), not ~0.3 s later.
  const auto [offset_snap, resets_snap] = offset_after_dropout(true, 1.5, 1);
  EXPECT_LT(offset_snap, 1e-9);
  EXPECT_EQ(resets_snap, 1u);
  // Without the snap the EMA/SLERP blends the 10 cm in over (1−α)/α samples: after 2 scans
  // (40 samples) 0.95^40 of it is still there.
  const auto [offset_blend, resets_blend] = offset_after_dropout(false, 1.5, 40);
  EXPECT_NEAR(offset_blend, 0.1 * std::pow(0.95, 40), 2e-3);
  EXPECT_EQ(resets_blend, 0u);
  // A correction during normal operation (no IMU-only stretch) is still smoothed.
  const auto [offset_normal, resets_normal] = offset_after_dropout(true, 0.1, 1);
  EXPECT_GT(offset_normal, 0.05);
  EXPECT_EQ(resets_normal, 0u);
}

TEST(ForwardPropagator, BadSamplesNeverProduceNaNOrBackwardTime) {
  ForwardPropagator prop(params_for(PropagationMode::kIntegrated), {});
  prop.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  const double nan = std::nan("");
  std::vector<core::ImuSample> stream = {
      sample(1 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)),
      sample(2 * kPeriodNs, Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, 0, kG)),
      sample(3 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)),
      sample(2 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)),  // backwards
      sample(3 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)),  // duplicate
      sample(4 * kPeriodNs, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kG)),
  };
  int64_t last_t = -1;
  int outputs = 0;
  for (const auto& s : stream) {
    if (auto out = prop.on_imu(s)) {
      ++outputs;
      EXPECT_GT(out->t_ns, last_t);
      last_t = out->t_ns;
      EXPECT_TRUE(out->p_w_i.allFinite() && out->v_i.allFinite() && out->omega_i.allFinite());
      EXPECT_TRUE(out->pose_covariance.allFinite() && out->twist_covariance.allFinite());
    }
  }
  EXPECT_EQ(outputs, 3);
  EXPECT_EQ(prop.counters().dropped_non_finite, 1u);
  EXPECT_EQ(prop.counters().dropped_out_of_order, 2u);
  // A NaN anchor is refused.
  core::NavState bad = anchor_at(10 * kPeriodNs);
  bad.p_w_i.x() = nan;
  EXPECT_FALSE(prop.set_anchor(bad, small_covariance(), core::AccelNormaliser()).pose_taken);
}

TEST(ForwardPropagator, AccelerometerInGIsNormalisedLikeTheEstimator) {
  // Same motion fed in g and in m/s² with the estimator's normaliser: identical outputs.
  const auto g_units =
      core::AccelNormaliser::from_static_mean(1.0, core::AccelerationUnit::kAuto, kG, false);
  ASSERT_EQ(g_units.unit(), core::AccelerationUnit::kG);
  ForwardPropagator in_g(params_for(PropagationMode::kIntegrated), {});
  ForwardPropagator in_si(params_for(PropagationMode::kIntegrated), {});
  in_g.set_anchor(anchor_at(0), small_covariance(), g_units);
  in_si.set_anchor(anchor_at(0), small_covariance(), core::AccelNormaliser());
  const Eigen::Vector3d f_si(0.3, -0.1, kG + 0.2);
  for (int k = 1; k <= 50; ++k) {
    auto a = in_g.on_imu(sample(k * kPeriodNs, Eigen::Vector3d(0, 0, 0.2), f_si / g_units.scale()));
    auto b = in_si.on_imu(sample(k * kPeriodNs, Eigen::Vector3d(0, 0, 0.2), f_si));
    ASSERT_TRUE(a && b);
    EXPECT_NEAR((a->p_w_i_raw - b->p_w_i_raw).norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace frlio::flight
