// The threaded runtime produces the same corrected states as the deterministic runtime on the
// same input; IMU-rate mode outputs every IMU sample after the first anchor; baseline mode one
// output per scan with zero twist.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/deterministic_runtime.hpp"
#include "runtime/flight_runtime.hpp"
#include "sim/flight.hpp"

namespace frlio::runtime {
namespace {

struct Recorder : OutputSink {
  std::mutex mutex;
  std::vector<flight::FlightOutput> odometry;
  std::vector<int64_t> arrival_wall_ns;  ///< as handed to on_odometry, one per output
  std::vector<core::NavState> scan_states;
  std::vector<core::ScanStatus> scan_status;
  std::size_t paths = 0;
  void on_odometry(const flight::FlightOutput& out, int64_t arrival) override {
    std::lock_guard<std::mutex> lock(mutex);
    odometry.push_back(out);
    arrival_wall_ns.push_back(arrival);
  }
  void on_path(const std::vector<PathPose>&) override {
    std::lock_guard<std::mutex> lock(mutex);
    ++paths;
  }
  void on_scan(const pipeline::ScanOutput& scan) override {
    std::lock_guard<std::mutex> lock(mutex);
    scan_states.push_back(scan.result.state);
    scan_status.push_back(scan.result.status);
  }
};

sim::SimulatedFlight simulate(const char* scene, const char* trajectory, uint64_t seed) {
  sim::FlightConfig config;
  config.scene = scene;
  config.trajectory = trajectory;
  config.duration_s = 8.0;
  config.seed = seed;
  return sim::simulate(config);
}

const sim::SimulatedFlight& flight_fixture() {
  static const sim::SimulatedFlight flight = simulate("arena", "figure8", 7);
  return flight;
}

pipeline::PipelineParams pipeline_params() {
  pipeline::PipelineParams p;
  p.estimator.filter_size_surf_m = 0.3;
  p.estimator.filter_size_map_m = 0.3;
  return p;
}

// Feeds the flight in receive order (merging the IMU and LiDAR streams by receive time). The
// threaded runtime gets each IMU sample's arrival stamp; `arrivals` (optional) keeps them by t_ns.
// `speedup` > 0 paces the feed at that many times the recorded timing; 0 feeds at once.
template <typename Runtime>
void feed(const sim::SimulatedFlight& f, Runtime& rt,
          std::unordered_map<int64_t, int64_t>* arrivals = nullptr, double speedup = 0.0) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int64_t t0_ns = f.imu_receive_ns.empty() || f.lidar_receive_ns.empty()
                            ? 0
                            : std::min(f.imu_receive_ns.front(), f.lidar_receive_ns.front());
  std::size_t i = 0, l = 0;
  while (i < f.imu.size() || l < f.lidar.size()) {
    const bool take_imu =
        l >= f.lidar.size() || (i < f.imu.size() && f.imu_receive_ns[i] <= f.lidar_receive_ns[l]);
    if (speedup > 0) {
      const int64_t receive_ns = take_imu ? f.imu_receive_ns[i] : f.lidar_receive_ns[l];
      std::this_thread::sleep_until(wall_start + std::chrono::nanoseconds(static_cast<int64_t>(
                                                     (receive_ns - t0_ns) / speedup)));
    }
    if (take_imu) {
      if constexpr (std::is_same_v<Runtime, FlightRuntime>) {
        const int64_t arrival_ns = wall_now_ns();
        if (arrivals != nullptr) (*arrivals)[f.imu[i].t_ns] = arrival_ns;
        rt.push_imu(f.imu[i++], arrival_ns);
      } else {
        rt.push_imu(f.imu[i++]);
      }
    } else {
      rt.push_lidar(f.lidar[l++]);
    }
  }
}

// The deterministic runtime over the whole flight, into `rec`.
void run_deterministic(const sim::SimulatedFlight& f, const RuntimeParams& params, Recorder& rec) {
  DeterministicRuntime det(pipeline_params(), params, rec);
  feed(f, det);
  det.finish();
}

TEST(Runtime, ThreadedEqualsDeterministicCorrectedStates) {
  const sim::SimulatedFlight& f = flight_fixture();
  RuntimeParams params;
  Recorder det_rec, thr_rec;
  run_deterministic(f, params, det_rec);
  FlightRuntime thr(pipeline_params(), params, thr_rec);
  thr.start();
  std::unordered_map<int64_t, int64_t> arrivals;
  feed(f, thr, &arrivals);
  thr.stop();
  ASSERT_GT(det_rec.scan_states.size(), 50u);
  ASSERT_EQ(det_rec.scan_states.size(), thr_rec.scan_states.size());
  for (std::size_t k = 0; k < det_rec.scan_states.size(); ++k) {
    EXPECT_EQ(det_rec.scan_status[k], thr_rec.scan_status[k]) << "scan " << k;
    EXPECT_EQ(det_rec.scan_states[k].t_ns, thr_rec.scan_states[k].t_ns);
    EXPECT_EQ(det_rec.scan_states[k].p_w_i, thr_rec.scan_states[k].p_w_i) << "scan " << k;
    EXPECT_EQ(det_rec.scan_states[k].R_w_i, thr_rec.scan_states[k].R_w_i) << "scan " << k;
  }
  const RunReport r = thr.report();
  EXPECT_EQ(r.missed, 0u);
  EXPECT_EQ(r.imu_queue_dropped, 0u);
  EXPECT_EQ(r.mapping_queue_dropped, 0u);
  // Fed as fast as possible, so the first anchor arrives after many samples went by; every
  // sample from then on is output.
  EXPECT_GT(r.outputs, 0u);
  EXPECT_EQ(r.outputs, r.imu_after_first_anchor);
  // Every output carries the arrival stamp its sample was pushed with (the latency's start); the
  // deterministic runtime has none.
  ASSERT_EQ(thr_rec.arrival_wall_ns.size(), thr_rec.odometry.size());
  for (std::size_t k = 0; k < thr_rec.odometry.size(); ++k) {
    const auto it = arrivals.find(thr_rec.odometry[k].t_ns);
    ASSERT_NE(it, arrivals.end()) << "output " << k;
    ASSERT_EQ(thr_rec.arrival_wall_ns[k], it->second) << "output " << k;
  }
  for (int64_t a : det_rec.arrival_wall_ns) ASSERT_EQ(a, 0);
  EXPECT_EQ(r.imu_to_publish.count, r.outputs);

  // The arrival intervals of consecutive outputs, recomputed from the stamps the sink was given.
  ASSERT_GT(thr_rec.arrival_wall_ns.size(), 2u);
  double sum_us = 0, sum_sq_us2 = 0;
  const std::size_t n = thr_rec.arrival_wall_ns.size() - 1;
  for (std::size_t k = 1; k <= n; ++k) {
    const double d_us =
        1e-3 * static_cast<double>(thr_rec.arrival_wall_ns[k] - thr_rec.arrival_wall_ns[k - 1]);
    sum_us += d_us;
    sum_sq_us2 += d_us * d_us;
  }
  const double mean_us = sum_us / static_cast<double>(n);
  const double sigma_us =
      std::sqrt(std::max(0.0, sum_sq_us2 / static_cast<double>(n) - mean_us * mean_us));
  EXPECT_EQ(r.arrival_interval.count, n);
  EXPECT_EQ(r.publish_interval.count, n);
  EXPECT_NEAR(r.arrival_interval.mean_us, mean_us, 1e-6 * std::max(1.0, mean_us));
  EXPECT_NEAR(r.arrival_interval.stddev_us, sigma_us, 1e-3 + 1e-6 * sigma_us);
  // Means add up: mean(publish − arrival) = mean(publish) − mean(arrival).
  EXPECT_NEAR(r.interval_added_mean_us, r.publish_interval.mean_us - r.arrival_interval.mean_us,
              1e-3);
  EXPECT_GE(r.interval_added_stddev_us, 0.0);
}

TEST(Runtime, BlockedImuThreadIsWokenToApplyAnchorsBetweenSamples) {
  // Paced at the recorded timing, the IMU thread (blocking between samples) is asleep when most
  // anchors are published: it is woken for them, so they are applied off every sample's latency
  // path. (Real time, not faster: under ThreadSanitizer a scan takes tens of ms.)
  const sim::SimulatedFlight& f = flight_fixture();
  RuntimeParams params;
  params.imu_thread.spin_window_ns = 0;
  Recorder det_rec, thr_rec;
  run_deterministic(f, params, det_rec);
  FlightRuntime thr(pipeline_params(), params, thr_rec);
  thr.start();
  feed(f, thr, nullptr, 1.0);
  thr.stop();
  ASSERT_EQ(det_rec.scan_states.size(), thr_rec.scan_states.size());
  for (std::size_t k = 0; k < det_rec.scan_states.size(); ++k) {
    EXPECT_EQ(det_rec.scan_states[k].p_w_i, thr_rec.scan_states[k].p_w_i) << "scan " << k;
  }
  const RunReport r = thr.report();
  EXPECT_EQ(r.imu_polled, 0u);
  EXPECT_EQ(r.missed, 0u);
  EXPECT_EQ(r.outputs, r.imu_after_first_anchor);
  ASSERT_GT(r.imu_anchor.count, 40u);
  // Not every one (a sample may arrive first), but most: 5 ms between samples, and the mapping
  // thread publishes within a fraction of that after the sample that completes a scan.
  EXPECT_GT(r.anchors_while_waiting, r.imu_anchor.count / 2);
  EXPECT_LE(r.anchors_while_waiting, r.imu_anchor.count);
}

TEST(Runtime, ImuRateOutputsEverySampleAfterInitWithMonotonicStamps) {
  const sim::SimulatedFlight& f = flight_fixture();
  Recorder rec;
  DeterministicRuntime det(pipeline_params(), RuntimeParams{}, rec);
  feed(f, det);
  det.finish();
  const RunReport r = det.report();
  EXPECT_EQ(r.missed, 0u);
  std::string statuses;
  for (auto st : rec.scan_status) statuses += std::string(core::to_string(st)) + " ";
  ASSERT_GT(rec.odometry.size(), 1000u) << "scan statuses: " << statuses;
  for (std::size_t k = 1; k < rec.odometry.size(); ++k) {
    ASSERT_GT(rec.odometry[k].t_ns, rec.odometry[k - 1].t_ns);
    ASSERT_TRUE(rec.odometry[k].p_w_i.allFinite() && rec.odometry[k].v_i.allFinite());
  }
  EXPECT_GT(rec.paths, 10u);
}

TEST(Runtime, BaselineModePublishesOncePerScanWithZeroTwist) {
  const sim::SimulatedFlight& f = flight_fixture();
  Recorder rec;
  RuntimeParams params;
  params.mode = OutputMode::kScanRate;
  DeterministicRuntime det(pipeline_params(), params, rec);
  feed(f, det);
  det.finish();
  ASSERT_GT(rec.odometry.size(), 50u);
  EXPECT_LT(rec.odometry.size(), rec.scan_states.size() + 1);
  for (const auto& out : rec.odometry) {
    EXPECT_EQ(out.v_i, Eigen::Vector3d::Zero());
    EXPECT_EQ(out.omega_i, Eigen::Vector3d::Zero());
  }
}

// In the corridor (nothing constrains the position along it) the estimator flags its scans
// kDegraded; the flight layer must carry that into the health of the outputs anchored on them,
// at IMU rate and in the baseline mode, and keep the pose valid (finite).
TEST(Runtime, DegenerateScansMakeTheOutputsDegraded) {
  const sim::SimulatedFlight f = simulate("corridor", "hover", 2);
  for (OutputMode mode : {OutputMode::kImuRate, OutputMode::kScanRate}) {
    Recorder rec;
    RuntimeParams params;
    params.mode = mode;
    DeterministicRuntime det(pipeline_params(), params, rec);
    feed(f, det);
    det.finish();
    const auto degraded_scans =
        std::count(rec.scan_status.begin(), rec.scan_status.end(), core::ScanStatus::kDegraded);
    const auto ok_scans =
        std::count(rec.scan_status.begin(), rec.scan_status.end(), core::ScanStatus::kOk);
    ASSERT_GE(degraded_scans, 9 * (degraded_scans + ok_scans) / 10) << "the corridor is degenerate";
    std::size_t degraded = 0, corrected = 0;
    for (const auto& out : rec.odometry) {
      ASSERT_TRUE(out.p_w_i.allFinite());
      if (out.health == flight::Health::kDegraded) ++degraded;
      if (out.health == flight::Health::kCorrected) ++corrected;
    }
    ASSERT_GT(rec.odometry.size(), mode == OutputMode::kImuRate ? 1000u : 50u);
    if (mode == OutputMode::kScanRate) {
      // One output per updated scan: its health is exactly the scan's status.
      const auto map_scans = std::count(rec.scan_status.begin(), rec.scan_status.end(),
                                        core::ScanStatus::kMapInitialised);
      EXPECT_EQ(degraded, static_cast<std::size_t>(degraded_scans));
      EXPECT_EQ(corrected, static_cast<std::size_t>(ok_scans + map_scans));
    } else {
      EXPECT_GE(degraded, 9 * (degraded + corrected) / 10);
    }
  }
}

// Scans that arrive but register nothing (here: every point moved into the blind zone, as when
// the sensor is covered) carry only the estimator's IMU prediction. They must not count as
// corrections: the outputs age into imu_only instead of staying `corrected` while the flight
// layer dead-reckons.
TEST(Runtime, ScansWithoutRegistrationDoNotCountAsCorrections) {
  sim::SimulatedFlight f = flight_fixture();
  const int64_t t0 = f.imu.front().t_ns;
  const int64_t blank_from = t0 + 5'000'000'000;
  for (core::LidarPacket& packet : f.lidar) {
    if (packet.stamp_ns < blank_from) continue;
    for (core::LidarPoint& p : packet.points) p.x_m = p.y_m = p.z_m = 0.05f;  // inside `blind`
  }
  Recorder rec;
  DeterministicRuntime det(pipeline_params(), RuntimeParams{}, rec);
  feed(f, det);
  det.finish();
  ASSERT_FALSE(rec.odometry.empty());
  std::size_t checked = 0;
  const flight::FlightParams defaults = RuntimeParams{}.flight;
  for (const auto& out : rec.odometry) {
    ASSERT_TRUE(out.p_w_i.allFinite());
    if (out.t_ns < blank_from - 200'000'000) {
      EXPECT_NE(out.health, flight::Health::kImuOnly) << "before the blank scans";
    }
    // The last real scan may end up to one scan (0.1 s) after blank_from, plus its latency.
    if (out.t_ns > blank_from + static_cast<int64_t>((defaults.corrected_max_age_s + 0.2) * 1e9)) {
      ++checked;
      EXPECT_TRUE(out.health == flight::Health::kImuOnly || out.health == flight::Health::kInvalid)
          << "t = " << (out.t_ns - t0) * 1e-9 << " s: " << flight::to_string(out.health);
    }
  }
  EXPECT_GT(checked, 300u);
  // The estimator did see those scans (and found nothing to register).
  const auto registered = std::count_if(rec.scan_status.begin(), rec.scan_status.end(), [](auto s) {
    return s == core::ScanStatus::kOk || s == core::ScanStatus::kDegraded;
  });
  std::string statuses;
  for (auto st : rec.scan_status) statuses += std::string(core::to_string(st)) + " ";
  EXPECT_LT(registered, 55) << statuses;  // ~50 scans before 5 s, none after
  EXPECT_GT(rec.scan_status.size(), 70u);
}

}  // namespace
}  // namespace frlio::runtime
