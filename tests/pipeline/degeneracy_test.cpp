// Degeneracy detection on simulated flights: in the `corridor` scene (2 m wide, 40 m long, the end
// walls beyond the Mid-360's range) nothing constrains the position along the corridor, so the
// surfaces facing the least constrained direction must give next to no information there and the
// scan be flagged kDegraded; that direction and the posterior's most uncertain one must be the
// corridor axis. In the `arena` (a closed 6 × 6 × 12 m hall) no scan may be flagged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Eigenvalues>

#include "pipeline/config_bridge.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "sim/flight.hpp"
#include "sim_feed.hpp"

namespace frlio::pipeline {
namespace {

struct DegeneracyRun {
  int updated = 0;
  int degraded = 0;
  std::vector<double> min_eig_position;
  std::vector<double> facing_information;
  /// Per updated scan: |cos| between the reported weak axis (simulator world) and world y.
  std::vector<double> weak_axis_alignment_y;
  /// Per updated scan: |cos| between the most uncertain posterior position direction (moved into
  /// the simulator's world with the true attitude) and the world y axis (the corridor's axis).
  std::vector<double> uncertain_axis_alignment_y;
  double threshold = 0;
};

DegeneracyRun fly(const char* scene) {
  sim::FlightConfig c;
  c.scene = scene;
  c.trajectory = "hover";
  c.duration_s = 8.0;
  c.seed = 2;
  const sim::SimulatedFlight f = sim::simulate(c);
  const io::FrlioConfig cfg = test::default_config();
  LioPipeline pl(pipeline_params(cfg));
  DegeneracyRun run;
  run.threshold = cfg.estimator.degeneracy_min_facing_information;
  pl.set_scan_observer([&](const ScanOutput& o) {
    const core::ScanResult& r = o.result;
    if (r.status != core::ScanStatus::kOk && r.status != core::ScanStatus::kDegraded) return;
    ++run.updated;
    if (r.status == core::ScanStatus::kDegraded) ++run.degraded;
    run.min_eig_position.push_back(r.min_eig_position);
    run.facing_information.push_back(r.weak_axis_information);
    // Estimator world → simulator world: R_sim_est = R_w_i(true) · R_w_i(est)ᵀ.
    const Eigen::Matrix3d R_sim_est = f.truth->at(r.state.t_ns).R_w_i * r.state.R_w_i.transpose();
    const Eigen::Matrix3d P_pos = r.covariance.block<3, 3>(0, 0);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (P_pos + P_pos.transpose()));
    const Eigen::Vector3d most_uncertain_w = R_sim_est * es.eigenvectors().col(2);
    run.uncertain_axis_alignment_y.push_back(std::abs(most_uncertain_w.y()));
    run.weak_axis_alignment_y.push_back(std::abs((R_sim_est * r.weak_axis_position).y()));
  });
  test::feed_in_receive_order(f, pl);
  return run;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Degeneracy, CorridorAxisIsFlaggedDegenerate) {
  const DegeneracyRun run = fly("corridor");
  const double info = median(run.facing_information);
  const double align = median(run.uncertain_axis_alignment_y);
  const double weak_align = median(run.weak_axis_alignment_y);
  std::printf(
      "corridor hover 8 s: %d updated, %d degraded; facing information median %.2f (threshold "
      "%.1f), min eig (position) median %.2f; weak axis · corridor axis median %.3f, most "
      "uncertain axis · corridor axis median %.3f\n",
      run.updated, run.degraded, info, run.threshold, median(run.min_eig_position), weak_align,
      align);
  ASSERT_GT(run.updated, 50);
  // Nearly every updated scan is flagged (the first ones after the map is built may still carry
  // the map-building scan's full information).
  EXPECT_GE(run.degraded, run.updated * 9 / 10);
  EXPECT_LT(info, run.threshold);
  // The reported weak axis and the posterior's most uncertain one are the corridor's axis.
  EXPECT_GT(weak_align, 0.99);
  EXPECT_GT(align, 0.99);
}

TEST(Degeneracy, ClosedArenaIsNotFlagged) {
  const DegeneracyRun run = fly("arena");
  const double info = median(run.facing_information);
  std::printf(
      "arena hover 8 s: %d updated, %d degraded; facing information median %.2f min %.2f "
      "(threshold %.1f)\n",
      run.updated, run.degraded, info,
      *std::min_element(run.facing_information.begin(), run.facing_information.end()),
      run.threshold);
  ASSERT_GT(run.updated, 50);
  EXPECT_EQ(run.degraded, 0);
  EXPECT_GT(info, 2 * run.threshold);
}

}  // namespace
}  // namespace frlio::pipeline
