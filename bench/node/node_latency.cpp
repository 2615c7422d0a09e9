// Latency of the live node on loopback with mapping running. A forked "driver" process publishes a
// simulated flight (/livox/imu + /livox/lidar CustomMsg) at its recorded timing; this process runs
// the LiveNode (full LIO + flight layer) and two listeners. Measured:
//   - IMU sample received (taken from DDS) → /odom written (dds_write returned), in the node;
//   - the runtime's own IMU push → sink returned (run report);
//   - driver publish → node-side receive of /livox/imu (writer source timestamp → take, same host
//     CLOCK_REALTIME), i.e. the player → subscriber transport;
//   - node /odom write → a listener's receive (same process, Cyclone local delivery).
//
//   node_latency [--duration S] [--seed N] [--imu-spin-us W] [--imu-cpu N] [--no-imu-fifo]
//                [--keep-cpu-awake]   (with --imu-cpu: that CPU kept from idling, docs/flight.md)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"
#include "io/config/default_config.hpp"
#include "node/live_node.hpp"
#include "runtime/latency_histogram.hpp"
#include "sim/flight.hpp"
#include "sim/flight_output.hpp"

namespace {

using namespace std::chrono_literals;
using frlio::runtime::LatencyHistogram;
using frlio::runtime::LatencySummary;

int play_driver(const frlio::dds::ParticipantOptions& opts, const frlio::sim::SimulatedFlight& f) {
  frlio::dds::Participant p(opts);
  frlio::dds::Publisher imu(p, "/livox/imu", "sensor_msgs/msg/Imu");
  frlio::dds::Publisher lidar(p, "/livox/lidar", "livox_ros_driver2/msg/CustomMsg");
  if (!imu.wait_for_subscribers(10s, 2).ok || !lidar.wait_for_subscribers(10s).ok) return 3;
  std::this_thread::sleep_for(300ms);
  const int64_t t0 = std::min(f.imu_receive_ns.front(), f.lidar_receive_ns.front());
  const auto wall0 = std::chrono::steady_clock::now();
  std::size_t i = 0, l = 0;
  while (i < f.imu.size() || l < f.lidar.size()) {
    const bool take_imu =
        l >= f.lidar.size() || (i < f.imu.size() && f.imu_receive_ns[i] <= f.lidar_receive_ns[l]);
    const int64_t t = take_imu ? f.imu_receive_ns[i] : f.lidar_receive_ns[l];
    std::this_thread::sleep_until(wall0 + std::chrono::nanoseconds(t - t0));
    if (take_imu) {
      imu.publish(frlio::sim::to_imu_msg(f.imu[i++]));
    } else {
      lidar.publish(frlio::sim::to_custom_msg(f.lidar[l++]));
    }
  }
  std::this_thread::sleep_for(300ms);
  return 0;
}

/// Takes samples of one topic and records receive − source time (both CLOCK_REALTIME).
class TransportListener {
 public:
  TransportListener(frlio::dds::Participant& p, const std::string& topic, const std::string& type)
      : sub_(p, topic, type), thread_([this] { loop(); }) {}
  ~TransportListener() { stop(); }
  void stop() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }
  LatencySummary summary() const { return latency_.summary(); }

 private:
  void loop() {
    std::vector<frlio::dds::ReceivedSample> batch;
    while (!done_) {
      if (!sub_.wait(20ms)) continue;
      batch.clear();
      sub_.take_cdr(batch, 256);
      for (const auto& s : batch) latency_.record_ns(s.receive_time_ns - s.source_time_ns);
    }
  }
  frlio::dds::Subscriber sub_;
  LatencyHistogram latency_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

void row(const char* what, const LatencySummary& s) {
  std::printf("| %s | %llu | %.1f | %.1f | %.1f | %.1f |\n", what,
              static_cast<unsigned long long>(s.count), s.p50_us, s.p99_us, s.p999_us, s.max_us);
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 20.0;
  uint64_t seed = 3;
  frlio::node::LiveNodeOptions node_options;  // IMU thread SCHED_FIFO when permitted
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--duration") && k + 1 < argc) {
      duration_s = std::atof(argv[++k]);
    } else if (!std::strcmp(argv[k], "--seed") && k + 1 < argc) {
      seed = std::strtoull(argv[++k], nullptr, 10);
    } else if (!std::strcmp(argv[k], "--imu-spin-us") && k + 1 < argc) {
      node_options.imu_thread.spin_window_ns = static_cast<int64_t>(std::atof(argv[++k]) * 1e3);
    } else if (!std::strcmp(argv[k], "--imu-cpu") && k + 1 < argc) {
      node_options.imu_thread.cpu = std::atoi(argv[++k]);  // the node's IMU reader follows it
    } else if (!std::strcmp(argv[k], "--no-imu-fifo")) {
      node_options.imu_thread.fifo = false;
    } else if (!std::strcmp(argv[k], "--keep-cpu-awake")) {
      node_options.imu_thread.keep_cpu_awake = true;
    } else {
      std::fprintf(stderr,
                   "usage: node_latency [--duration S] [--seed N] [--imu-spin-us W] "
                   "[--imu-cpu N] [--no-imu-fifo] [--keep-cpu-awake]\n");
      return 2;
    }
  }
  frlio::sim::FlightConfig config;
  config.scene = "arena";
  config.trajectory = "figure8";
  config.duration_s = duration_s;
  config.seed = seed;
  const frlio::sim::SimulatedFlight flight = frlio::sim::simulate(config);

  std::random_device rd;
  frlio::dds::ParticipantOptions opts;
  opts.domain_id = 1 + rd() % 200;
  opts.localhost_only = true;
  const pid_t child = fork();  // before any DDS entity exists in this process
  if (child < 0) return 1;
  if (child == 0) _exit(play_driver(opts, flight));

  frlio::dds::Participant participant(opts);
  const frlio::io::ConfigLoadResult cfg = frlio::io::load_default_config();
  frlio::node::LiveNode node(participant, cfg.config, node_options);
  node.start();
  std::printf("IMU thread: %s\n", node.imu_thread_setup().c_str());
  TransportListener imu_listener(participant, "/livox/imu", "sensor_msgs/msg/Imu");
  TransportListener odom_listener(participant, "/odom", "nav_msgs/msg/Odometry");
  int status = 0;
  waitpid(child, &status, 0);
  std::this_thread::sleep_for(300ms);
  node.stop();
  imu_listener.stop();
  odom_listener.stop();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "node_latency: driver process failed (status %d)\n", status);
    return 1;
  }
  const frlio::node::NodeReport nr = node.node_report();
  const frlio::runtime::RunReport rr = node.run_report();
  std::printf(
      "flight %.0f s (seed %llu), IMU received %llu, /odom %llu, missed %llu, scans %lld\n\n",
      duration_s, static_cast<unsigned long long>(seed),
      static_cast<unsigned long long>(nr.imu.received),
      static_cast<unsigned long long>(nr.outputs.odometry),
      static_cast<unsigned long long>(rr.missed),
      static_cast<long long>(rr.pipeline.scans_processed));
  std::printf("| latency | n | p50 µs | p99 µs | p99.9 µs | max µs |\n|---|---|---|---|---|---|\n");
  row("IMU received → published (sink returned)", rr.imu_to_publish);
  row("  of which received → taken by the IMU thread", rr.imu_wait);
  row("  of which taken → published", rr.imu_processing);
  row("driver publish → receive, /livox/imu (2 processes)", imu_listener.summary());
  row("/odom write → listener receive (same process)", odom_listener.summary());
  row("    stage: apply a new anchor (each one)", rr.imu_anchor);
  row("    stage: propagate + filter", rr.imu_propagate);
  row("    stage: sink (/odom, /tf written)", rr.imu_sink);
  row("scan processing (mapping thread)", rr.scan_total);
  const frlio::runtime::ThreadUsage& u = rr.imu_thread_usage;
  std::printf(
      "\nIMU thread: %s; page faults %ld, context switches %ld voluntary / %ld involuntary; "
      "anchors applied between samples %llu of %llu\n",
      rr.imu_thread_fifo ? "SCHED_FIFO" : "normal scheduling", u.minor_faults + u.major_faults,
      u.voluntary_switches, u.involuntary_switches,
      static_cast<unsigned long long>(rr.anchors_while_waiting),
      static_cast<unsigned long long>(rr.propagator.anchors_taken));
  return 0;
}
