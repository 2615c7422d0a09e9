// End-to-end estimator runs on the synthetic room: accuracy, unit invariance, determinism,
// independence of instances, init refusal and data-condition statuses.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/estimator.hpp"
#include "core/so3.hpp"
#include "synthetic.hpp"

namespace frlio::core {
namespace {

struct RunLog {
  std::vector<ScanResult> results;
  std::vector<int64_t> t_ns;
};

struct Stream {
  std::vector<ImuSample> imu;
  std::vector<LidarScan> scans;
};

Stream make_stream(const test::TrajectoryFn& traj, double duration_s,
                   const test::SyntheticConfig& cfg) {
  Stream s;
  s.imu = test::make_imu(traj, duration_s + 0.2, cfg);
  for (int k = 0; (k + 1) * cfg.scan_period_s <= duration_s; ++k) {
    s.scans.push_back(test::make_scan(traj, k * cfg.scan_period_s, cfg, k));
  }
  return s;
}

// Feeds IMU up to one sample past each scan end, then the scan (what the pipeline does).
struct Feeder {
  const Stream& s;
  std::size_t next_imu = 0;
  std::size_t next_scan = 0;
  bool step(Estimator& e, ScanResult& out) {
    if (next_scan >= s.scans.size()) return false;
    const LidarScan& scan = s.scans[next_scan++];
    while (next_imu < s.imu.size() && s.imu[next_imu].t_ns <= scan.end_ns)
      e.add_imu(s.imu[next_imu++]);
    if (next_imu < s.imu.size()) e.add_imu(s.imu[next_imu++]);
    e.process_scan(scan, out);
    return true;
  }
};

RunLog run_all(const Stream& s, const EstimatorParams& p) {
  Estimator e(p);
  Feeder f{s};
  RunLog run;
  ScanResult r;
  while (f.step(e, r)) run.results.push_back(r);
  return run;
}

// Position/attitude error against truth (estimator world = truth world shifted by the start
// position: both gravity-aligned with zero initial yaw).
struct Errors {
  double rmse_m = 0, max_m = 0, max_rot_rad = 0;
  int updated = 0;
};
Errors errors(const RunLog& run, const test::TrajectoryFn& traj, const test::SyntheticConfig& cfg) {
  Errors e;
  const Eigen::Vector3d p0 = traj(0).p_w_i;
  double sum2 = 0;
  for (const ScanResult& r : run.results) {
    if (r.status != ScanStatus::kOk) continue;
    const test::Pose truth = traj(1e-9 * double(r.state.t_ns - cfg.t0_ns));
    const double err = (r.state.p_w_i - (truth.p_w_i - p0)).norm();
    sum2 += err * err;
    e.max_m = std::max(e.max_m, err);
    e.max_rot_rad =
        std::max(e.max_rot_rad, so3::log(truth.R_w_i.transpose() * r.state.R_w_i).norm());
    ++e.updated;
  }
  e.rmse_m = e.updated > 0 ? std::sqrt(sum2 / e.updated) : INFINITY;
  return e;
}

EstimatorParams room_params() {
  EstimatorParams p;
  p.filter_size_surf_m = 0.3;
  p.filter_size_map_m = 0.3;
  p.det_range_m = 20.0;
  p.cube_side_length_m = 100.0;
  return p;
}

TEST(Estimator, TracksWobbleFlightInRoom) {
  test::SyntheticConfig cfg;
  cfg.range_noise_m = 0.01;
  const auto traj = test::wobble_trajectory(1.5);
  const Stream s = make_stream(traj, 7.0, cfg);
  const RunLog run = run_all(s, room_params());
  ASSERT_EQ(run.results.size(), s.scans.size());
  // The statuses walk through init → map → updates.
  EXPECT_EQ(run.results.front().status, ScanStatus::kInitialising);
  int initialised = 0, map_init = 0;
  for (const auto& r : run.results) {
    initialised += r.status == ScanStatus::kInitialised;
    map_init += r.status == ScanStatus::kMapInitialised;
  }
  EXPECT_EQ(initialised, 1);
  EXPECT_EQ(map_init, 1);
  const Errors e = errors(run, traj, cfg);
  EXPECT_GT(e.updated, 50);
  EXPECT_LT(e.rmse_m, 0.04);  // measured 0.026 m (1 cm range noise; drift of the self-built map)
  EXPECT_LT(e.max_m, 0.05);
  EXPECT_LT(e.max_rot_rad, 0.01);
  const ScanResult& last = run.results.back();
  EXPECT_EQ(last.state.t_ns, s.scans.back().end_ns);
  EXPECT_EQ(last.registered_points_w.size(), static_cast<std::size_t>(last.input_points));
  EXPECT_GT(last.effective_points, 100);
  EXPECT_GE(last.iterations, 1);
  EXPECT_LE(last.iterations, room_params().max_iteration + 1);
  EXPECT_GT(last.map_points, 1000u);
  EXPECT_GT(last.timings.total_us, 0.0);
  // Registered points lie on the room's surfaces.
  double worst = 0;
  const test::Pose pe = traj(1e-9 * double(last.state.t_ns - cfg.t0_ns));
  for (std::size_t i = 0; i < last.registered_points_w.size(); i += 10) {
    const Eigen::Vector3d q = last.registered_points_w[i].cast<double>() + traj(0).p_w_i;
    const Eigen::Vector3d o = pe.R_w_i * cfg.t_i_l + pe.p_w_i;
    const double r = test::cast_room(o, (q - o).normalized());
    worst = std::max(worst, std::abs(r - (q - o).norm()));
  }
  EXPECT_LT(worst, 0.1);
}

TEST(Estimator, GUnitImuGivesSameTrajectoryAsMetresPerSecondSquared) {
  test::SyntheticConfig cfg_m, cfg_g;
  cfg_g.acc_unit_scale = 9.80665;
  const auto traj = test::wobble_trajectory(1.2);
  const RunLog a = run_all(make_stream(traj, 3.0, cfg_m), room_params());
  const RunLog b = run_all(make_stream(traj, 3.0, cfg_g), room_params());
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    EXPECT_EQ(a.results[i].status, b.results[i].status) << i;
    EXPECT_LT((a.results[i].state.p_w_i - b.results[i].state.p_w_i).norm(), 1e-6) << i;
    EXPECT_LT((a.results[i].state.v_w - b.results[i].state.v_w).norm(), 1e-6) << i;
  }
}

TEST(Estimator, DeterministicAndInstancesIndependent) {
  test::SyntheticConfig cfg;
  cfg.range_noise_m = 0.01;
  const auto traj = test::wobble_trajectory(1.2);
  const Stream s = make_stream(traj, 2.5, cfg);
  const RunLog alone = run_all(s, room_params());
  // Two instances in one process, interleaved scan by scan, and a second solo run.
  Estimator e1(room_params()), e2(room_params());
  Feeder f1{s}, f2{s};
  ScanResult r1, r2;
  std::size_t i = 0;
  while (f1.step(e1, r1) && f2.step(e2, r2)) {
    const ScanResult& ref = alone.results[i++];
    for (const ScanResult* r : {&r1, &r2}) {
      EXPECT_EQ(r->status, ref.status);
      EXPECT_EQ(r->state.p_w_i, ref.state.p_w_i);  // bit-identical
      EXPECT_EQ(r->state.R_w_i, ref.state.R_w_i);
      EXPECT_EQ(r->covariance, ref.covariance);
      EXPECT_EQ(r->registered_points_w, ref.registered_points_w);
    }
  }
  EXPECT_EQ(i, alone.results.size());
}

TEST(Estimator, RefusesInitWhileMovingThenInitialisesWhenStill) {
  test::SyntheticConfig cfg;
  // Moving from t = 0 for 1.5 s, then still (the wobble frozen at its 1.5 s pose).
  const auto moving = test::wobble_trajectory(-1.0);
  const test::TrajectoryFn traj = [moving](double t) { return moving(std::min(t, 1.5)); };
  const Stream s = make_stream(traj, 4.0, cfg);
  const RunLog run = run_all(s, room_params());
  int rejected = 0;
  std::size_t first_init = run.results.size();
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    rejected += run.results[i].status == ScanStatus::kRejectedInitMotion;
    if (run.results[i].status == ScanStatus::kInitialised && first_init == run.results.size())
      first_init = i;
    EXPECT_EQ(has_state(run.results[i].status), i >= first_init) << i;
  }
  EXPECT_GE(rejected, 1);
  ASSERT_LT(first_init, run.results.size());
  // Init happened on still data only: after 1.5 s + the 1 s window.
  EXPECT_GE(run.results[first_init].state.t_ns, cfg.t0_ns + 2'500'000'000 - 100'000'000);
  EXPECT_EQ(run.results.back().status, ScanStatus::kOk);
}

TEST(Estimator, DataConditionsAreStatusesAndEstimatorRecovers) {
  test::SyntheticConfig cfg;
  const auto traj = test::wobble_trajectory(1.2);
  const Stream s = make_stream(traj, 4.0, cfg);
  Estimator e(room_params());
  Feeder f{s};
  ScanResult r;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(f.step(e, r));
  ASSERT_EQ(r.status, ScanStatus::kOk);
  const NavState before = e.state();
  // A stale scan (ends before the state) is skipped.
  ScanResult stale = e.process_scan(s.scans[5]);
  EXPECT_EQ(stale.status, ScanStatus::kStaleScan);
  EXPECT_EQ(e.state().p_w_i, before.p_w_i);
  // Out-of-order and NaN IMU samples are dropped and counted.
  const EstimatorCounters c0 = e.counters();
  e.add_imu(s.imu[10]);
  ImuSample bad = s.imu[f.next_imu];
  bad.gyro_rad_s.x() = std::numeric_limits<double>::quiet_NaN();
  e.add_imu(bad);
  EXPECT_EQ(e.counters().imu_dropped_out_of_order, c0.imu_dropped_out_of_order + 1);
  EXPECT_EQ(e.counters().imu_dropped_invalid, c0.imu_dropped_invalid + 1);
  // An empty scan: prediction only.
  LidarScan empty = s.scans[f.next_scan];
  empty.points.clear();
  while (f.next_imu < s.imu.size() && s.imu[f.next_imu].t_ns <= empty.end_ns + 5'000'000)
    e.add_imu(s.imu[f.next_imu++]);
  ++f.next_scan;
  EXPECT_EQ(e.process_scan(empty).status, ScanStatus::kTooFewPoints);
  // A scan with NaN points: they are dropped, the rest registers.
  LidarScan with_nan = s.scans[f.next_scan];
  with_nan.points[3].x_m = std::numeric_limits<float>::quiet_NaN();
  while (f.next_imu < s.imu.size() && s.imu[f.next_imu].t_ns <= with_nan.end_ns + 5'000'000)
    e.add_imu(s.imu[f.next_imu++]);
  ++f.next_scan;
  const ScanResult rn = e.process_scan(with_nan);
  EXPECT_EQ(rn.status, ScanStatus::kOk);
  EXPECT_EQ(rn.input_points, static_cast<int>(with_nan.points.size()) - 1);
  // An IMU outage: skip 0.3 s of IMU, the next scan reports the gap, later ones recover.
  const int64_t resume = s.scans[f.next_scan + 3].start_ns;
  while (f.next_imu < s.imu.size() && s.imu[f.next_imu].t_ns < resume) ++f.next_imu;
  ++f.next_scan;
  ++f.next_scan;
  ++f.next_scan;
  ASSERT_TRUE(f.step(e, r));
  EXPECT_EQ(r.status, ScanStatus::kImuGap);
  int ok_after = 0;
  while (f.step(e, r)) ok_after += r.status == ScanStatus::kOk;
  EXPECT_GT(ok_after, 5);
  EXPECT_EQ(r.status, ScanStatus::kOk);
  e.reset();
  EXPECT_FALSE(e.initialised());
  EXPECT_EQ(e.map_size(), 0u);
}

// The standstill hold on the synthetic room: held while the vehicle stands, ended within 2.5 scans
// of the first motion, and not armed again by a reset once the vehicle has moved (an IMU clock jump
// in flight), while a fresh estimator on the same still data holds.
TEST(Estimator, StandstillHoldEndsAtMotionAndAResetAfterMotionDoesNotArmIt) {
  EstimatorParams p = room_params();
  p.init.standstill.enabled = true;
  test::SyntheticConfig cfg;
  const Stream moving_later = make_stream(test::wobble_trajectory(2.5), 4.0, cfg);
  Estimator e(p);
  Feeder f{moving_later};
  ScanResult r;
  int held = 0;
  int64_t last_held_ns = 0;
  while (f.step(e, r)) {
    if (!r.standstill) continue;
    ++held;
    last_held_ns = r.state.t_ns;
    EXPECT_LT(r.state.v_w.norm(), 0.01);
  }
  EXPECT_GE(held, 8);  // init at 1 s, motion at 2.5 s
  EXPECT_LT(last_held_ns, cfg.t0_ns + 2'750'000'000);
  EXPECT_EQ(r.status, ScanStatus::kOk);

  test::SyntheticConfig later = cfg;
  later.t0_ns = cfg.t0_ns + 10'000'000'000;
  const Stream still = make_stream(test::wobble_trajectory(100.0), 3.0, later);
  const auto held_scans = [&still](Estimator& est) {
    Feeder g{still};
    ScanResult s;
    int n = 0;
    bool initialised = false;
    while (g.step(est, s)) {
      n += s.standstill;
      initialised |= s.status == ScanStatus::kInitialised;
    }
    EXPECT_TRUE(initialised);
    return n;
  };
  e.reset();
  EXPECT_EQ(held_scans(e), 0);
  Estimator fresh(p);
  EXPECT_GE(held_scans(fresh), 8);
}

TEST(Estimator, InvalidParamsThrowNamingTheKey) {
  EstimatorParams p;
  p.cube_side_length_m = 100.0;
  p.det_range_m = 40.0;  // L < 3 D
  try {
    Estimator e(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("cube_side_length"), std::string::npos);
  }
  EXPECT_TRUE(EstimatorParams{}.validate().empty());
}

}  // namespace
}  // namespace frlio::core
