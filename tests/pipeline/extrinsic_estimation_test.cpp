// Online extrinsic estimation (mapping.extrinsic_est_en: true) on a simulated flight with rich
// rotation (arena `aggressive`: ±30° tilt, 3 m/s): starting from a mount perturbed by 3 cm and 2°,
// the estimated T_i_l must move towards the simulator's true one. The extrinsic prior is widened
// to match the perturbation (5 cm, ~3° σ): the default prior (σ 3 mm, 0.2°) says the mount is
// known, so it would (correctly) not move.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "pipeline/config_bridge.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "sim/flight.hpp"
#include "sim_feed.hpp"

namespace frlio::pipeline {
namespace {

struct ExtrinsicError {
  double translation_m = 0;
  double rotation_deg = 0;
};

ExtrinsicError error_of(const Eigen::Matrix3d& R_est, const Eigen::Vector3d& t_est,
                        const Eigen::Isometry3d& truth) {
  const Eigen::AngleAxisd d(truth.rotation().transpose() * R_est);
  return {(t_est - truth.translation()).norm(), d.angle() * 180.0 / M_PI};
}

TEST(ExtrinsicEstimation, PerturbedMountConvergesTowardsTruthOnAnAggressiveFlight) {
  sim::FlightConfig c;
  c.scene = "arena";
  c.trajectory = "aggressive";
  c.duration_s = 20.0;
  c.seed = 4;
  const sim::SimulatedFlight f = sim::simulate(c);
  const Eigen::Isometry3d T_i_l = f.truth->T_i_l();

  io::FrlioConfig cfg = test::default_config();
  core::EstimatorParams& e = cfg.estimator;
  e.extrinsic.estimate_online = true;
  const Eigen::Vector3d dt_m = Eigen::Vector3d(1.0, -1.0, 1.0).normalized() * 0.03;
  const Eigen::Vector3d dtheta_rad =
      Eigen::Vector3d(1.0, -1.0, 0.5).normalized() * (2.0 * M_PI / 180);
  e.extrinsic.t_i_l_m = T_i_l.translation() + dt_m;
  e.extrinsic.R_i_l =
      T_i_l.rotation() *
      Eigen::AngleAxisd(dtheta_rad.norm(), dtheta_rad.normalized()).toRotationMatrix();
  e.initial_cov.t_i_l_var = 0.05 * 0.05;
  e.initial_cov.R_i_l_var = std::pow(3.0 * M_PI / 180, 2);
  const ExtrinsicError start = error_of(e.extrinsic.R_i_l, e.extrinsic.t_i_l_m, T_i_l);

  LioPipeline pl(pipeline_params(cfg));
  ExtrinsicError last;
  int updated = 0;
  pl.set_scan_observer([&](const ScanOutput& o) {
    const core::ScanResult& r = o.result;
    if (r.status != core::ScanStatus::kOk && r.status != core::ScanStatus::kDegraded) return;
    ++updated;
    last = error_of(r.state.R_i_l, r.state.t_i_l, T_i_l);
    ASSERT_TRUE(r.state.t_i_l.allFinite());
  });
  test::feed_in_receive_order(f, pl);
  std::printf(
      "extrinsic, arena aggressive 20 s, %d updates: start %.1f mm / %.2f deg -> end %.1f mm "
      "/ %.2f deg\n",
      updated, 1e3 * start.translation_m, start.rotation_deg, 1e3 * last.translation_m,
      last.rotation_deg);
  RecordProperty("extrinsic_end_mm", std::to_string(1e3 * last.translation_m));
  RecordProperty("extrinsic_end_deg", std::to_string(last.rotation_deg));
  ASSERT_GT(updated, 150);
  // Measured: 30.0 mm / 2.00° → 8.2 mm / 0.57° after 20 s (seed 4). Bounds 12 mm / 0.8°: the
  // estimate must have removed at least 60 % of both errors.
  EXPECT_LT(last.translation_m, 0.012);
  EXPECT_LT(last.rotation_deg, 0.8);
}

}  // namespace
}  // namespace frlio::pipeline
