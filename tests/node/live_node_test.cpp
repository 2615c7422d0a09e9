// The live node on loopback DDS, fed by a "driver" publishing a simulated flight at its recorded
// timing: /odom at IMU rate matching the deterministic replay of the same input, malformed
// samples rejected and counted, a LiDAR silence (odometry continues, health says imu_only) and a
// publisher restart (the node keeps working).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/config/default_config.hpp"
#include "node/live_node.hpp"
#include "node_test_support.hpp"
#include "output/flight_replay.hpp"
#include "pipeline/config_bridge.hpp"
#include "runtime/deterministic_runtime.hpp"
#include "runtime/realtime_threads.hpp"

namespace frlio::node {
namespace {

using namespace std::chrono_literals;
using test::FlightPlayer;
using test::OdomRecorder;

struct Recorder : runtime::OutputSink {
  std::mutex mutex;
  std::vector<flight::FlightOutput> odometry;
  std::vector<int64_t> arrival_age_ns;  ///< callback time − the sample's arrival stamp
  std::vector<core::NavState> scan_states;
  void on_odometry(const flight::FlightOutput& out, int64_t arrival_wall_ns) override {
    const int64_t now_ns = runtime::wall_now_ns();
    std::lock_guard<std::mutex> lock(mutex);
    odometry.push_back(out);
    arrival_age_ns.push_back(arrival_wall_ns == 0 ? -1 : now_ns - arrival_wall_ns);
  }
  void on_scan(const pipeline::ScanOutput& scan) override {
    if (!runtime::scan_has_state(scan)) return;
    std::lock_guard<std::mutex> lock(mutex);
    scan_states.push_back(scan.result.state);
  }
};

/// 6 s of figure-8 in the arena (static start for the IMU init): short enough for a < 10 s test.
const sim::SimulatedFlight& flight_fixture() {
  static const sim::SimulatedFlight flight = [] {
    sim::FlightConfig config;
    config.scene = "arena";
    config.trajectory = "figure8";
    config.duration_s = 6.0;
    config.seed = 7;
    return sim::simulate(config);
  }();
  return flight;
}

io::FrlioConfig default_config() {
  io::ConfigLoadResult r = io::load_default_config();
  EXPECT_TRUE(r.ok());
  return r.config;
}

/// The deterministic runtime over the same messages (receive order, converted as on the wire).
void replay_deterministic(const sim::SimulatedFlight& f, const io::FrlioConfig& cfg,
                          Recorder& rec) {
  runtime::DeterministicRuntime det(pipeline::pipeline_params(cfg), output::runtime_params(cfg),
                                    rec);
  for (const test::FlightMessage& m : test::receive_order(f)) {
    if (m.is_imu) {
      det.push_imu(test::wire_imu(f, m.index));
    } else {
      det.push_lidar(test::wire_lidar(f, m.index));
    }
  }
  det.finish();
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(LiveNode, OdomAtImuRateMatchesDeterministicReplay) {
  const sim::SimulatedFlight& f = flight_fixture();
  const io::FrlioConfig cfg = default_config();
  const dds::ParticipantOptions opts = test::loopback_options();
  dds::Participant node_participant(opts);  // first in the process: owns the domain
  Recorder live;
  LiveNodeOptions options;
  options.observer = &live;  // kAuto: the LiDAR type comes from discovery
  LiveNode node(node_participant, cfg, options);
  node.start();
  dds::Participant listener(opts);
  OdomRecorder odom(listener);
  FlightPlayer player(opts);
  ASSERT_TRUE(player.wait_for_node(5s));
  ASSERT_TRUE(odom.wait_for_node(5s));
  const auto order = test::receive_order(f);
  player.play(f, order, order.front().receive_ns, std::numeric_limits<int64_t>::max());
  std::this_thread::sleep_for(300ms);  // the last scans and outputs
  node.stop();
  odom.stop();

  Recorder det;
  replay_deterministic(f, cfg, det);
  ASSERT_GT(det.odometry.size(), 500u);

  const NodeReport nr = node.node_report();
  const runtime::RunReport rr = node.run_report();
  // Reliable, and the reader history holds 2 s: nothing may be lost in-process.
  EXPECT_EQ(nr.imu.received, f.imu.size());
  EXPECT_EQ(nr.lidar.received, f.lidar.size());
  EXPECT_EQ(nr.imu.rejected() + nr.lidar.rejected(), 0u);
  EXPECT_EQ(nr.lidar.ros_type, "livox_ros_driver2/msg/CustomMsg");
  EXPECT_EQ(rr.missed, 0u);

  // Rate: every IMU sample after the first output (init done) should give one /odom sample.
  const std::vector<OdomRecorder::Pose> received = odom.poses();
  ASSERT_FALSE(received.empty());
  const int64_t first_t = det.odometry.front().t_ns;
  const auto after_init = static_cast<std::size_t>(std::count_if(
      f.imu.begin(), f.imu.end(), [&](const core::ImuSample& s) { return s.t_ns >= first_t; }));
  EXPECT_GE(double(received.size()), 0.95 * double(after_init))
      << received.size() << " /odom for " << after_init << " IMU samples after init";

  // The corrected (scan) states: the same pipeline on the same messages. DDS delivers IMU and
  // LiDAR on two readers, so their interleaving differs from the bag; the pipeline syncs by
  // stamps, so the states are expected to agree to rounding.
  ASSERT_GT(live.scan_states.size(), 30u);
  ASSERT_EQ(live.scan_states.size(), det.scan_states.size());
  double scan_dp_max = 0;
  for (std::size_t k = 0; k < det.scan_states.size(); ++k) {
    EXPECT_EQ(live.scan_states[k].t_ns, det.scan_states[k].t_ns);
    scan_dp_max =
        std::max(scan_dp_max, (live.scan_states[k].p_w_i - det.scan_states[k].p_w_i).norm());
  }
  EXPECT_LT(scan_dp_max, 1e-9);

  // IMU-rate poses, matched by stamp. The deterministic runtime makes an anchor usable 20 ms after
  // its scan completes; live, it is usable when the mapping thread finishes (wall time), so a few
  // samples per scan are propagated from the previous anchor, and the output filter (alpha 0.05)
  // carries that difference for a few tens of samples. Integrated propagation re-integrates from
  // each anchor, so the two differ by what one scan's IMU-only prediction misses and the
  // correction fixes: measured here 0.2 mm median, 1.3 mm / 1.4e-4 rad worst (loaded 2-core box).
  // Tolerances 5 mm median, 2 cm / 0.5 deg worst: a late anchor on a busier machine may cover more
  // samples, but a wrong input path (lost, duplicated or misordered samples) is far beyond them
  // (84 lost IMU samples gave 0.2 m median).
  std::map<int64_t, const flight::FlightOutput*> by_stamp;
  for (const flight::FlightOutput& o : det.odometry) by_stamp[o.t_ns] = &o;
  std::vector<double> dp, dq;
  for (const OdomRecorder::Pose& p : received) {
    const auto it = by_stamp.find(p.t_ns);
    if (it == by_stamp.end()) continue;
    dp.push_back((p.p - it->second->p_w_i).norm());
    dq.push_back(angle_between(p.q, it->second->q_w_i));
  }
  ASSERT_GE(double(dp.size()), 0.95 * double(received.size()));
  std::vector<double> sorted = dp;
  std::sort(sorted.begin(), sorted.end());
  const double dp_median = sorted[sorted.size() / 2];
  const double dp_max = sorted.back();
  const double dq_max = *std::max_element(dq.begin(), dq.end());
  std::printf(
      "live vs deterministic: %zu poses, position median %.2e m max %.2e m, rotation max "
      "%.2e rad; receive->published p50 %.1f us p99 %.1f us\n",
      dp.size(), dp_median, dp_max, dq_max, rr.imu_to_publish.p50_us, rr.imu_to_publish.p99_us);
  EXPECT_LT(dp_median, 0.005);
  EXPECT_LT(dp_max, 0.02);
  EXPECT_LT(dq_max, 0.5 * M_PI / 180.0);
  EXPECT_EQ(rr.imu_to_publish.count, rr.outputs);
  // Each output reached the sink with its sample's DDS receive stamp: set, and in the past.
  ASSERT_EQ(live.arrival_age_ns.size(), live.odometry.size());
  for (int64_t age_ns : live.arrival_age_ns) ASSERT_GE(age_ns, 0);
}

TEST(LiveNode, MalformedSamplesAreRejectedAndCountedNeverUsed) {
  const dds::ParticipantOptions opts = test::loopback_options();
  dds::Participant node_participant(opts);
  LiveNodeOptions options;
  options.lidar_message = LidarMessage::kCustomMsg;
  options.limits.max_points_per_message = 100;
  // The real-time pair on one CPU: the IMU reader follows the IMU thread there.
  const int cpu = runtime::last_allowed_cpu();
  options.imu_thread.cpu = cpu;
  LiveNode node(node_participant, default_config(), options);
  node.start();
  const std::string setup = node.imu_thread_setup();
  EXPECT_NE(setup.find("pinned to CPU " + std::to_string(cpu)), std::string::npos) << setup;
  EXPECT_NE(setup.find("IMU reader on CPU " + std::to_string(cpu)), std::string::npos) << setup;
  EXPECT_NE(setup.find("(SCHED_FIFO"), std::string::npos) << setup;  // taken, or said refused

  dds::Participant driver(opts);
  dds::Publisher lidar(driver, "/livox/lidar", "livox_ros_driver2/msg/CustomMsg");
  dds::Publisher imu(driver, "/livox/imu", "sensor_msgs/msg/Imu");
  ASSERT_TRUE(lidar.wait_for_subscribers(5s).ok);
  ASSERT_TRUE(imu.wait_for_subscribers(5s).ok);

  const auto packet = [](std::size_t n) {
    io::msg::CustomMsg m;
    m.timebase = 1'700'000'000'000'000'000;
    m.point_num = static_cast<uint32_t>(n);
    m.points.resize(n);
    for (std::size_t k = 0; k < n; ++k) m.points[k] = {uint32_t(k), 2.0f, 1.0f, 0.5f, 10, 0, 0};
    return m;
  };
  io::msg::CustomMsg mismatch = packet(3);
  mismatch.point_num = 10;  // disagrees with the 3 points sent
  io::msg::CustomMsg nan_point = packet(3);
  nan_point.points[1].y = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(lidar.publish(mismatch).ok);
  ASSERT_TRUE(lidar.publish(nan_point).ok);
  ASSERT_TRUE(lidar.publish(packet(150)).ok);  // over the node's limit
  ASSERT_TRUE(lidar.publish(packet(50)).ok);   // fine

  io::msg::Imu good;
  good.header.stamp = io::msg::Time::from_ns(1'700'000'000'000'000'000);
  good.linear_acceleration = {0, 0, 1};
  io::msg::Imu bad = good;
  bad.angular_velocity.z = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(imu.publish(bad).ok);
  ASSERT_TRUE(imu.publish(good).ok);

  std::this_thread::sleep_for(500ms);
  node.stop();
  const NodeReport r = node.node_report();
  EXPECT_EQ(r.lidar.received, 4u);
  EXPECT_EQ(r.lidar.rejected_inconsistent, 1u);
  EXPECT_EQ(r.lidar.rejected_non_finite, 1u);
  EXPECT_EQ(r.lidar.rejected_oversized, 1u);
  EXPECT_EQ(r.lidar.accepted, 1u);
  EXPECT_EQ(r.imu.received, 2u);
  EXPECT_EQ(r.imu.rejected_non_finite, 1u);
  EXPECT_EQ(r.imu.accepted, 1u);
  EXPECT_NE(r.lidar.last_reject.find("oversized"), std::string::npos) << r.lidar.last_reject;
  EXPECT_EQ(r.outputs.write_errors, 0u);
}

/// Received /diagnostics: (receive order) the odometry status's health value.
class DiagnosticsRecorder {
 public:
  explicit DiagnosticsRecorder(dds::Participant& p)
      : sub_(p, "/diagnostics", "diagnostic_msgs/msg/DiagnosticArray") {}
  void poll() {
    std::vector<io::msg::DiagnosticArray> batch;
    sub_.take(batch);
    for (const auto& a : batch) {
      for (const auto& s : a.status) {
        if (s.name != "frlio: odometry") continue;
        for (const auto& kv : s.values)
          if (kv.key == "health") health.push_back(kv.value);
      }
    }
  }
  std::vector<std::string> health;

 private:
  dds::Subscriber sub_;
};

TEST(LiveNode, LidarSilenceThenPublisherRestart) {
  const sim::SimulatedFlight& f = flight_fixture();
  const dds::ParticipantOptions opts = test::loopback_options();
  dds::Participant node_participant(opts);
  Recorder live;
  LiveNodeOptions options;
  options.observer = &live;
  options.lidar_message = LidarMessage::kCustomMsg;
  options.diagnostics_period_s = 0.2;
  LiveNode node(node_participant, default_config(), options);
  node.start();
  dds::Participant listener(opts);
  OdomRecorder odom(listener);
  DiagnosticsRecorder diagnostics(listener);

  const auto order = test::receive_order(f);
  const int64_t t0 = order.front().receive_ns;
  const int64_t s = 1'000'000'000;
  // LiDAR silent for 0.9 s (beyond corrected_max_age 0.25 s, within the 1 s IMU-only horizon).
  const int64_t mute_from = t0 + 29 * s / 10, mute_to = t0 + 38 * s / 10, restart = t0 + 4 * s;
  std::vector<std::string> health_during_silence;
  {
    FlightPlayer first(opts);
    ASSERT_TRUE(first.wait_for_node(5s));
    ASSERT_TRUE(odom.wait_for_node(5s));
    first.play(f, order, t0, mute_to - s / 5, mute_from, mute_to);  // until 0.7 s into the silence
    diagnostics.poll();
    const std::size_t before = diagnostics.health.size();
    first.play(f, order, mute_to - s / 5, restart, mute_from, mute_to);
    diagnostics.poll();
    health_during_silence.assign(diagnostics.health.begin() + long(before),
                                 diagnostics.health.end());
  }                           // the driver goes away (its writers are deleted) ...
  FlightPlayer second(opts);  // ... and a new one starts where it stopped
  ASSERT_TRUE(second.wait_for_node(5s));
  second.play(f, order, restart, std::numeric_limits<int64_t>::max());
  std::this_thread::sleep_for(400ms);
  diagnostics.poll();
  node.stop();
  odom.stop();

  // Odometry kept coming through the silence: one /odom per IMU sample there.
  const auto received = odom.poses();
  const auto in = [](int64_t t, int64_t a, int64_t b) { return t >= a && t < b; };
  const auto odom_in = std::count_if(received.begin(), received.end(),
                                     [&](const auto& p) { return in(p.t_ns, mute_from, mute_to); });
  const auto imu_in = std::count_if(f.imu.begin(), f.imu.end(), [&](const core::ImuSample& x) {
    return in(x.t_ns, mute_from, mute_to);
  });
  EXPECT_GE(double(odom_in), 0.95 * double(imu_in));
  // The health said so while it happened (diagnostics every 0.2 s).
  EXPECT_NE(std::find(health_during_silence.begin(), health_during_silence.end(), "imu_only"),
            health_during_silence.end())
      << "health values: " << ::testing::PrintToString(health_during_silence);
  {
    std::lock_guard<std::mutex> lock(live.mutex);
    const auto imu_only = std::count_if(live.odometry.begin(), live.odometry.end(), [&](auto& o) {
      return in(o.t_ns, mute_from, mute_to) && o.health == flight::Health::kImuOnly;
    });
    EXPECT_GT(imu_only, 0);
  }

  // After the restart: more odometry, new corrected scans, and the health back to corrected.
  const auto odom_after = std::count_if(received.begin(), received.end(),
                                        [&](const auto& p) { return p.t_ns >= restart; });
  const auto imu_after = std::count_if(f.imu.begin(), f.imu.end(),
                                       [&](const core::ImuSample& x) { return x.t_ns >= restart; });
  EXPECT_GE(double(odom_after), 0.95 * double(imu_after));
  std::lock_guard<std::mutex> lock(live.mutex);
  const auto scans_after = std::count_if(live.scan_states.begin(), live.scan_states.end(),
                                         [&](const auto& st) { return st.t_ns > restart; });
  EXPECT_GT(scans_after, 5);
  ASSERT_FALSE(live.odometry.empty());
  EXPECT_EQ(live.odometry.back().health, flight::Health::kCorrected);
  ASSERT_FALSE(diagnostics.health.empty());
  EXPECT_EQ(diagnostics.health.back(), "corrected");
}

}  // namespace
}  // namespace frlio::node
