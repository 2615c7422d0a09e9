// The threaded runtime produces the same corrected states as the deterministic runtime on the
// same input; IMU-rate mode outputs every IMU sample after the first anchor; baseline mode one
// output per scan with zero twist.
#include <algorithm>
#include <chrono>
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

const sim::SimulatedFlight& flight_fixture() {
  static const sim::SimulatedFlight flight = [] {
    sim::FlightConfig config;
    config.scene = "arena";
    config.trajectory = "figure8";
    config.duration_s = 8.0;
    config.seed = 7;
    return sim::simulate(config);
  }();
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

}  // namespace
}  // namespace frlio::runtime
