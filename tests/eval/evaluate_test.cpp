// End-to-end: the paper protocol on a synthetic flight, and the report outputs.
#include "eval/evaluate.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "eval/report.hpp"
#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;
using testing::pose;
using testing::yaw;

// Hover until 2 s, then a figure-eight with yaw; analytic so any stamp can be sampled.
PoseSample flight(double t) {
  const double s = std::max(0.0, t - 2.0);
  const double ramp = std::min(1.0, s / 1.0);  // smooth-ish start
  const Eigen::Vector3d p(1.5 * std::sin(0.8 * s) * ramp, 0.8 * std::sin(1.6 * s) * ramp,
                          1.0 + 0.2 * std::sin(0.5 * s) * ramp);
  return pose(t, p, yaw(0.3 * s));
}

struct Scenario {
  GroundTruth gt;
  Estimate est;
  Eigen::Matrix3d R_est_gt;
  Eigen::Vector3d t_est_gt;
};

// Estimate = T_est_gt · gt (an arbitrary world frame) until 9 s, then drifting 3 cm/s in x.
Scenario make_scenario() {
  Scenario sc;
  sc.R_est_gt =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  sc.t_est_gt = Eigen::Vector3d(-2, 5, 0.5);
  // Same 200 Hz stamps as the estimate, so association is exact and so is the alignment.
  for (int k = 0; k <= 4000; ++k) sc.gt.poses.push_back(flight(k * 0.005));
  sc.est.label = "synthetic";
  for (int k = 0; k <= 3990; ++k) {  // 200 Hz
    const double t = k * 0.005;
    PoseSample p = flight(t);
    p.p_w_b = sc.R_est_gt * p.p_w_b + sc.t_est_gt;
    p.q_w_b = Eigen::Quaterniond(sc.R_est_gt) * p.q_w_b;
    if (t > 9.0) p.p_w_b += sc.R_est_gt * Eigen::Vector3d(0.03 * (t - 9.0), 0, 0);
    sc.est.poses.push_back(p);
  }
  return sc;
}

TEST(Evaluate, OnsetWindowAlignmentRecoversTheFrameAndIgnoresLaterDrift) {
  const Scenario sc = make_scenario();
  const EvalReport report = evaluate(sc.gt, std::span<const Estimate>(&sc.est, 1), EvalConfig{});
  ASSERT_TRUE(report.onset.found);
  // Speed exceeds 0.1 m/s shortly after 2 s (the ramp), well before 2.3 s.
  EXPECT_GT(report.onset.t_ns, ns(2.0));
  EXPECT_LT(report.onset.t_ns, ns(2.3));
  ASSERT_EQ(report.estimates.size(), 1u);
  const EstimateResult& r = report.estimates[0];
  EXPECT_TRUE(r.alignment.transform.well_conditioned);
  EXPECT_LT((r.alignment.transform.R - sc.R_est_gt.transpose()).norm(), 1e-9);
  EXPECT_LT((r.alignment.transform.t + sc.R_est_gt.transpose() * sc.t_est_gt).norm(), 1e-9);
  // Up to 9 s (past the window end, onset + 5 s) the estimate is exact.
  for (size_t k = 0; k < r.ate.t_ns.size(); ++k) {
    if (r.ate.t_ns[k] <= ns(9.0)) {
      ASSERT_LT(r.ate.translation_error_m[k], 1e-9) << k;
    }
  }
  // After 9 s the drift is 3 cm/s: at 19.95 s it is 0.3285 m.
  EXPECT_NEAR(r.ate.translation_m.max, 0.03 * 10.95, 1e-9);
  // RPE over 1 s: exactly 3 cm for pairs wholly after 9 s, 0 before.
  ASSERT_EQ(r.rpe.size(), 1u);
  EXPECT_NEAR(r.rpe[0].translation_m.max, 0.03, 1e-9);
  EXPECT_NEAR(r.rpe[0].translation_m.min, 0.0, 1e-9);
  EXPECT_NEAR(r.header_intervals.mean_ms, 5.0, 1e-9);
}

TEST(Evaluate, WholeAndNoneAlignment) {
  Scenario sc = make_scenario();
  EvalConfig config;
  config.align = AlignMode::kNone;
  const EvalReport none = evaluate(sc.gt, std::span<const Estimate>(&sc.est, 1), config);
  EXPECT_GT(none.estimates[0].ate.translation_m.min, 1.0);  // the frames differ by metres
  config.align = AlignMode::kWhole;
  const EvalReport whole = evaluate(sc.gt, std::span<const Estimate>(&sc.est, 1), config);
  config.align = AlignMode::kOnsetWindow;
  const EvalReport onset = evaluate(sc.gt, std::span<const Estimate>(&sc.est, 1), config);
  // Whole-trajectory alignment minimises the summed squared error over all pairs, so no other
  // rigid transform (the onset-window one included) can give a lower RMSE.
  EXPECT_LE(whole.estimates[0].ate.translation_m.rmse, onset.estimates[0].ate.translation_m.rmse);
  // The onset report carries the whole-flight figure beside its own; the others do not.
  ASSERT_TRUE(onset.estimates[0].ate_rmse_whole_alignment_m.has_value());
  EXPECT_NEAR(*onset.estimates[0].ate_rmse_whole_alignment_m,
              whole.estimates[0].ate.translation_m.rmse, 1e-12);
  EXPECT_GT(onset.estimates[0].ate.translation_m.rmse,
            *onset.estimates[0].ate_rmse_whole_alignment_m + 0.01);  // the later drift
  EXPECT_FALSE(whole.estimates[0].ate_rmse_whole_alignment_m.has_value());
  EXPECT_FALSE(none.estimates[0].ate_rmse_whole_alignment_m.has_value());
}

TEST(Evaluate, WarnsWhenTheOnsetWindowBarelyMoves) {
  Scenario sc = make_scenario();
  const EvalReport wide = evaluate(sc.gt, std::span<const Estimate>(&sc.est, 1), EvalConfig{});
  for (const std::string& w : wide.estimates[0].warnings) {
    EXPECT_EQ(w.find("poorly determined"), std::string::npos) << w;
  }
  EXPECT_GT(wide.estimates[0].alignment.transform.dst_spread_m(1), 0.1);
  // A hover-like start: 4 cm of motion over the window. Fast enough to count as motion onset
  // (> 0.1 m/s), too small to fix a rotation.
  GroundTruth gt;
  Estimate est;
  est.label = "hover";
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 0.005;
    const double s = std::max(0.0, t - 2.0);
    const Eigen::Vector3d p(0.04 * std::sin(3.0 * s), 0.04 * std::sin(4.0 * s),
                            1.0 + 0.02 * std::sin(2.0 * s));
    gt.poses.push_back(pose(t, p, yaw(0.1 * s)));
    est.poses.push_back(gt.poses.back());
  }
  const EvalReport small = evaluate(gt, std::span<const Estimate>(&est, 1), EvalConfig{});
  ASSERT_TRUE(small.onset.found);
  EXPECT_LT(small.estimates[0].alignment.transform.dst_spread_m(1), 0.1);
  bool warned = false;
  for (const std::string& w : small.estimates[0].warnings) {
    warned = warned || w.find("poorly determined") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

TEST(Evaluate, NoOverlapIsAWarningNotACrash) {
  GroundTruth gt;
  for (int k = 0; k < 100; ++k) gt.poses.push_back(pose(k * 0.01, {0, 0, 0}));
  Estimate est;
  est.label = "late";
  for (int k = 0; k < 100; ++k) est.poses.push_back(pose(100 + k * 0.01, {0, 0, 0}));
  const EvalReport report = evaluate(gt, std::span<const Estimate>(&est, 1), EvalConfig{});
  EXPECT_EQ(report.estimates[0].associated, 0u);
  EXPECT_FALSE(report.estimates[0].warnings.empty());
  const std::string md = to_markdown(report);
  EXPECT_NE(md.find("no estimate pose overlaps"), std::string::npos);
}

TEST(Evaluate, WritesJsonMarkdownAndPlotScripts) {
  Scenario sc = make_scenario();
  for (const auto& p : sc.est.poses) {
    sc.est.velocity.push_back({p.t_ns, Eigen::Vector3d(0.1, 0, 0)});
    sc.est.velocity_raw.push_back({p.t_ns, Eigen::Vector3d(0.2, 0, 0)});
  }
  EvalConfig config;
  DropoutOptions dropout;
  dropout.window = {ns(10.0), ns(11.5)};
  config.dropouts.push_back(dropout);
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("frlio_eval_outputs_test_" + std::to_string(::getpid())))
                              .string();
  std::filesystem::remove_all(dir);
  OutputOptions out;
  out.dir = dir;
  out.plot.run_gnuplot = false;  // gnuplot itself is exercised by the CLI smoke run
  WrittenOutputs written;
  const EvalReport report =
      evaluate_and_write(sc.gt, std::span<const Estimate>(&sc.est, 1), config, out, &written);
  std::ifstream json(written.json_path);
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"label\":\"synthetic\""), std::string::npos);
  EXPECT_NE(text.find("\"rmse_m\":"), std::string::npos);
  EXPECT_NE(text.find("\"filter_noise\""), std::string::npos);
  EXPECT_NE(text.find("\"reconverge_s\""), std::string::npos);
  ASSERT_TRUE(report.estimates[0].filter_noise);
  EXPECT_NEAR(report.estimates[0].filter_noise->removed_std_mps.x(), 0.0, 1e-12);
  std::vector<std::string> names;
  for (const auto& s : written.plots.scripts) names.push_back(std::filesystem::path(s).filename());
  for (const char* expected :
       {"intervals.gp", "trajectory.gp", "ate_over_time.gp", "velocity.gp", "dropout1.gp"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/est0_intervals.dat"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace frlio::eval
