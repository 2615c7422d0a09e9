// End-to-end: a simulated Mid-360 flight (frlio::sim, arena, figure-eight, IMU in g with noise and
// bias, 2 cm range noise) through the Preprocessor and the Estimator with the shipped default
// config (config/mid360.yaml); ATE after a least-squares rigid alignment computed here (Kabsch on
// positions, the whole trajectory).
//
// History: this test used to run EstimatorParams' built-in defaults (FAST-LIO's outdoor 0.5 m
// scan and map voxels) and got 0.56 m ATE. In the 6 × 6 m arena 0.5 m map voxels leave a few
// points per wall and pillar, so the 5 nearest neighbours (up to √5 m away) straddle corners and
// the plane fits are wrong; the default config's 0.2 m voxels are what the Mid-360 indoors needs.
// Same flight, same code, 0.5 m voxels and no decimation: 31 cm ATE through `frlio replay`; the
// default config: 2.3 cm.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "core/estimator.hpp"
#include "core/input/preprocessor.hpp"
#include "io/config/config_yaml.hpp"
#include "sim/flight.hpp"

namespace frlio::core {
namespace {

struct Ate {
  double rmse_m = 0, max_m = 0;
  int n = 0;
};

// Rigid (rotation + translation) least-squares alignment of est onto truth, then RMSE.
Ate ate(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& truth) {
  Ate a;
  a.n = static_cast<int>(est.size());
  if (a.n < 3) return a;
  Eigen::Vector3d me = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (int i = 0; i < a.n; ++i) {
    me += est[i];
    mt += truth[i];
  }
  me /= a.n;
  mt /= a.n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i = 0; i < a.n; ++i) C += (truth[i] - mt) * (est[i] - me).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  double sum2 = 0;
  for (int i = 0; i < a.n; ++i) {
    const double e = (R * (est[i] - me) + mt - truth[i]).norm();
    sum2 += e * e;
    a.max_m = std::max(a.max_m, e);
  }
  a.rmse_m = std::sqrt(sum2 / a.n);
  return a;
}

io::FrlioConfig default_config() {
  const io::ConfigLoadResult r =
      io::load_config_file(std::string(FRLIO_SOURCE_DIR) + "/config/mid360.yaml");
  EXPECT_TRUE(r.ok());
  return r.config;
}

sim::SimulatedFlight arena_figure8(double duration_s, uint32_t seed, bool vibration = true) {
  sim::FlightConfig fc;
  fc.imu.vibration = vibration;
  fc.scene = "arena";
  fc.trajectory = "figure8";
  fc.duration_s = duration_s;
  fc.seed = seed;
  fc.lidar_message_rate_hz = 10.0;  // whole scans
  return sim::simulate(fc);
}

// Whole 10 Hz scans (no accumulator) → Preprocessor → Estimator, IMU fed up to each scan end and
// one sample past it, as Estimator::process_scan asks; on_scan sees every result.
template <class OnScan>
void run_flight(const sim::SimulatedFlight& flight, const io::FrlioConfig& cfg,
                const EstimatorParams& params, OnScan on_scan) {
  Estimator e(params);
  const Preprocessor pre(cfg.preprocess);
  std::vector<ImuSample> imu = flight.imu;
  std::sort(imu.begin(), imu.end(),
            [](const ImuSample& a, const ImuSample& b) { return a.t_ns < b.t_ns; });
  std::size_t ni = 0;
  ScanResult r;
  LidarScan raw, scan;
  for (std::size_t k = 0; k < flight.lidar.size(); ++k) {
    raw.start_ns = flight.lidar_windows[k].start_ns;
    raw.end_ns = flight.lidar_windows[k].end_ns;
    raw.points = flight.lidar[k].points;
    (void)pre.process(raw, scan);
    while (ni < imu.size() && imu[ni].t_ns <= scan.end_ns) e.add_imu(imu[ni++]);
    if (ni < imu.size()) e.add_imu(imu[ni++]);
    e.process_scan(scan, r);
    on_scan(r);
  }
}

struct FlightOutcome {
  int ok = 0, degraded = 0, other = 0;
  Ate ate;
};

FlightOutcome run_arena_figure8(bool vibration) {
  const sim::SimulatedFlight flight = arena_figure8(20.0, 3, vibration);
  EXPECT_FALSE(flight.lidar.empty());

  const io::FrlioConfig cfg = default_config();
  EstimatorParams p = cfg.estimator;
  // The simulated mount is the datasheet's, as in the config; take it from the truth anyway.
  p.extrinsic.t_i_l_m = flight.truth->T_i_l().translation();
  p.extrinsic.R_i_l = flight.truth->T_i_l().rotation();
  std::vector<Eigen::Vector3d> est, truth;
  FlightOutcome o;
  std::array<int, 16> status_count{};
  run_flight(flight, cfg, p, [&](const ScanResult& r) {
    ++status_count[static_cast<int>(r.status)];
    if (r.status == ScanStatus::kOk || r.status == ScanStatus::kDegraded) {
      (r.status == ScanStatus::kOk ? o.ok : o.degraded)++;
      est.push_back(r.state.p_w_i);
      truth.push_back(flight.truth->at(r.state.t_ns).p_w_i);
    } else if (has_state(r.status) && r.status != ScanStatus::kMapInitialised &&
               r.status != ScanStatus::kInitialised) {
      ++o.other;
    }
  });
  for (int s = 0; s < 11; ++s) {
    if (status_count[s] > 0)
      std::printf("status %s: %d\n", std::string(to_string(ScanStatus(s))).c_str(),
                  status_count[s]);
  }
  o.ate = ate(est, truth);
  std::printf(
      "sim arena figure8 20 s (vibration %s): %d ok, %d degraded, %d other; ATE RMSE %.4f m, "
      "max %.4f m\n",
      vibration ? "on" : "off", o.ok, o.degraded, o.other, o.ate.rmse_m, o.ate.max_m);
  ::testing::Test::RecordProperty("ate_rmse_mm", static_cast<int>(o.ate.rmse_m * 1000));
  return o;
}

// Measured on this flight (whole-trajectory alignment): 0.72 cm RMSE / 1.6 cm max without
// vibration, 0.88 cm / 2.0 cm with it (session 10; 1.78 / 4.8 and 1.98 / 5.4 when first written;
// issue target: 2 cm). The bounds (3 cm, 8 cm) leave room for
// compiler/platform rounding differences, and still catch the 0.5 m-voxel failure (0.3-0.56 m) or
// a divergence; the accuracy table (scripts/accuracy_table.sh) tracks the last centimetre.
TEST(EstimatorSim, ArenaFigureEightAccuracyNoVibration) {
  const FlightOutcome o = run_arena_figure8(false);
  EXPECT_GT(o.ok + o.degraded, 180);  // 200 scans minus the 1 s init, the init and map scans
  EXPECT_EQ(o.other, 0);
  EXPECT_LT(o.ate.rmse_m, 0.03);
  EXPECT_LT(o.ate.max_m, 0.08);
}

// Rotor vibration (117-256 Hz, aliased) from power-up: the init motion check on 0.1 s block means
// accepts it, and the estimate stays as accurate.
TEST(EstimatorSim, ArenaFigureEightAccuracyWithVibration) {
  const FlightOutcome o = run_arena_figure8(true);
  EXPECT_GT(o.ok + o.degraded, 180);
  EXPECT_EQ(o.other, 0);
  EXPECT_LT(o.ate.rmse_m, 0.03);
  EXPECT_LT(o.ate.max_m, 0.08);
}

// The standstill hold (init.standstill_*, on in the default config) on the same kind of flight:
// from init until the vehicle first moves the estimate stays put, and the hold ends within 2.5
// scans of the true motion onset. Measured on this flight: 14 scans held, the last 0.1 s after
// the onset, drift 0.8 cm while held; without the hold z rises by 4.2 cm before the vehicle moves
// (`frlio replay`, the same flight in a bag).
TEST(EstimatorSim, StandstillHoldEndsAtTheFirstMotion) {
  const sim::SimulatedFlight flight = arena_figure8(6.0, 5);
  const int64_t onset_ns = flight.truth->static_until_ns();
  const io::FrlioConfig cfg = default_config();
  ASSERT_TRUE(cfg.estimator.init.standstill.enabled);
  int held = 0;
  int64_t last_held_ns = 0;
  double max_speed_held = 0.0, max_drift_held_m = 0.0;
  bool have_first = false;
  Eigen::Vector3d p_first = Eigen::Vector3d::Zero();
  run_flight(flight, cfg, cfg.estimator, [&](const ScanResult& r) {
    if (!has_state(r.status)) return;
    if (!have_first) {
      p_first = r.state.p_w_i;
      have_first = true;
    }
    if (!r.standstill) return;
    ++held;
    last_held_ns = r.state.t_ns;
    max_speed_held = std::max(max_speed_held, r.state.v_w.norm());
    max_drift_held_m = std::max(max_drift_held_m, (r.state.p_w_i - p_first).norm());
  });
  std::printf(
      "standstill: %d scans held, last %.3f s after the true onset; max speed %.4f m/s, "
      "max drift %.4f m while held\n",
      held, 1e-9 * double(last_held_ns - onset_ns), max_speed_held, max_drift_held_m);
  EXPECT_GE(held, 10);  // init at 1.1 s, motion at about 2.8 s
  EXPECT_LT(last_held_ns, onset_ns + 250'000'000);
  EXPECT_LT(max_speed_held, 0.02);
  EXPECT_LT(max_drift_held_m, 0.015);
}

}  // namespace
}  // namespace frlio::core
