// Dropout drift, max error and re-convergence with a held (zero-order-hold) estimate.
#include "eval/dropout.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;
using testing::pose;

TEST(Dropout, DriftMaxAndReconvergence) {
  // gt static at the origin (100 Hz). Estimate (200 Hz): 1 cm y-offset always; during the
  // dropout [5, 6.5] s it drifts 0.1 m/s in x; from 6.7 s the drift is corrected.
  std::vector<PoseSample> gt, est;
  for (int k = 0; k <= 1000; ++k) gt.push_back(pose(k * 0.01, {0, 0, 0}));
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.005;
    double x = 0;
    if (t > 5.0 + 1e-9 && t < 6.7 - 1e-9) x = 0.1 * (std::min(t, 6.5) - 5.0);
    est.push_back(pose(t, {x, 0.01, 0}));
  }
  DropoutOptions options;
  options.window = {ns(5.0), ns(6.5)};
  const DropoutResult r = analyze_dropout(est, gt, options);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.error_at_start_m, 0.01, 1e-12);
  EXPECT_NEAR(r.error_at_end_m, std::hypot(0.15, 0.01), 1e-9);
  EXPECT_NEAR(r.drift_m, std::hypot(0.15, 0.01) - 0.01, 1e-9);
  EXPECT_NEAR(r.drift_vector_m.x(), 0.15, 1e-9);
  EXPECT_NEAR(r.max_error_in_window_m, std::hypot(0.15, 0.01), 1e-9);
  EXPECT_NEAR(r.pre_level_m, 0.01, 1e-12);
  ASSERT_TRUE(r.reconverge_s);
  EXPECT_NEAR(*r.reconverge_s, 0.2, 1e-9);  // first gt stamp ≥ 6.5 s with error ≤ 2 cm: 6.7 s
}

TEST(Dropout, FrozenOutputIsHeldAgainstMovingGroundTruth) {
  // gt moves 1 m/s in x; a baseline estimate stops publishing during [2, 3.5] s.
  std::vector<PoseSample> gt, est;
  for (int k = 0; k <= 600; ++k) gt.push_back(pose(k * 0.01, {k * 0.01, 0, 0}));
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.1;
    if (t > 2.0 + 1e-9 && t < 3.5 - 1e-9) continue;
    est.push_back(pose(t, {t, 0.01, 0}));
  }
  DropoutOptions options;
  options.window = {ns(2.0), ns(3.45)};
  const DropoutResult r = analyze_dropout(est, gt, options);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.error_at_start_m, 0.01, 1e-9);
  EXPECT_NEAR(r.error_at_end_m, std::hypot(1.45, 0.01), 1e-9);
  EXPECT_NEAR(r.max_error_in_window_m, std::hypot(1.45, 0.01), 1e-9);
  // The level is the 1 cm at the output's own stamps; the first output after the window has it.
  EXPECT_NEAR(r.pre_level_m, 0.01, 1e-9);
  ASSERT_TRUE(r.reconverge_s);
  EXPECT_NEAR(*r.reconverge_s, 0.05, 1e-9);
}

TEST(Dropout, ReconvergenceOfALowRateOutputIsJudgedAtItsOwnStamps) {
  // gt moves 1 m/s in x; a 10 Hz estimate is 1 cm off at its stamps before the dropout [2, 3] s
  // and 8 cm off for the first second after it. Held between outputs, its pre-dropout error
  // ramps 1..9 cm (RMS ≈ 5 cm), so "≤ 2 × the held level" would call 8 cm re-converged at once.
  std::vector<PoseSample> gt, est;
  for (int k = 0; k <= 600; ++k) gt.push_back(pose(k * 0.01, {k * 0.01, 0, 0}));
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.1;
    if (t > 2.0 + 1e-9 && t < 3.0 - 1e-9) continue;
    const double off = t > 3.0 - 1e-9 && t < 4.0 - 1e-9 ? 0.08 : 0.01;
    est.push_back(pose(t, {t, off, 0}));
  }
  DropoutOptions options;
  options.window = {ns(2.0), ns(3.0)};
  const DropoutResult r = analyze_dropout(est, gt, options);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.pre_level_m, 0.01, 1e-9);
  ASSERT_TRUE(r.reconverge_s);
  EXPECT_NEAR(*r.reconverge_s, 1.0, 1e-6);  // the first 1 cm output after the window: 4.0 s
}

TEST(Dropout, ReconvergenceCountsTheScanCorrectionsTheOutputStandsOn) {
  // gt static. A 200 Hz output propagated from 10 Hz scan corrections that reach it 7 ms after the
  // scan's end; dropout [5, 6.5] s: no correction newer than 5.0 until the scan ending at 6.6 s.
  // The error is 1 cm, 6 cm while IMU-only, 3 cm on the first correction after the return and 1 cm
  // from the second: back (≤ 2 cm) at the output 6.71 s, standing on 2 corrections.
  std::vector<PoseSample> gt, est;
  std::vector<CorrectionSample> corrections;
  for (int k = 0; k <= 1000; ++k) gt.push_back(pose(k * 0.01, {0, 0, 0}));
  for (int k = 0; k <= 2000; ++k) {
    const int64_t t = ns(k * 0.005);
    int64_t anchor = ns(std::floor((k * 0.005 - 0.007) * 10 + 1e-9) / 10);
    if (anchor > ns(5.0) && anchor < ns(6.6)) anchor = ns(5.0);
    double off = 0.01;
    if (anchor == ns(5.0) && t > ns(5.0)) off = 0.06;
    if (anchor == ns(6.6)) off = 0.03;
    est.push_back({t, {off, 0, 0}, Eigen::Quaterniond::Identity()});
    corrections.push_back({t, anchor});
  }
  DropoutOptions options;
  options.window = {ns(5.0), ns(6.5)};
  const DropoutResult r = analyze_dropout(est, gt, options, corrections);
  ASSERT_TRUE(r.reconverge_s);
  EXPECT_NEAR(*r.reconverge_s, 0.21, 1e-9);
  ASSERT_TRUE(r.reconverge_corrections);
  EXPECT_EQ(*r.reconverge_corrections, 2);
  // Without the correction ages the count is unknown, not guessed.
  EXPECT_FALSE(analyze_dropout(est, gt, options).reconverge_corrections);
  // Corrections that stop before the re-converged output: unknown as well.
  const std::vector<CorrectionSample> short_list(corrections.begin(), corrections.begin() + 1300);
  EXPECT_FALSE(analyze_dropout(est, gt, options, short_list).reconverge_corrections);
  // An output that never left the bar is back on the pre-dropout correction: 0 new ones.
  options.reconverge_factor = 10;
  const DropoutResult at_once = analyze_dropout(est, gt, options, corrections);
  ASSERT_TRUE(at_once.reconverge_corrections);
  EXPECT_EQ(*at_once.reconverge_corrections, 0);
  EXPECT_NEAR(*at_once.reconverge_s, 0.0, 1e-9);
}

TEST(Dropout, NoEstimateBeforeTheWindowIsReportedNotThrown) {
  const std::vector<PoseSample> gt = {pose(0, {0, 0, 0}), pose(10, {0, 0, 0})};
  const std::vector<PoseSample> est = {pose(8, {0, 0, 0})};
  DropoutOptions options;
  options.window = {ns(1.0), ns(2.0)};
  const DropoutResult r = analyze_dropout(est, gt, options);
  EXPECT_FALSE(r.valid);
  EXPECT_FALSE(r.problem.empty());
  options.window = {ns(3.0), ns(2.0)};
  EXPECT_THROW(analyze_dropout(est, gt, options), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::eval
