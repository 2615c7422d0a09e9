// `frlio run`: the live ROS 2 node. Subscribes /livox/lidar and /livox/imu on DDS, runs the
// flight-ready LIO and publishes /odom, /tf, /path, /cloud_registered, /diagnostics (and PX4's
// /fmu/in/vehicle_visual_odometry with --px4) until Ctrl-C, SIGTERM or --duration.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "dds/participant.hpp"
#include "imu_thread_flags.hpp"
#include "io/config/config_yaml.hpp"
#include "io/config/default_config.hpp"
#include "node/live_node.hpp"
#include "stop_signal.hpp"

namespace frlio::apps {
namespace {

struct RunArgs {
  std::string config;
  uint32_t domain = 0;
  bool localhost = false;
  std::string interface;
  bool px4 = false;
  bool px4_north_aligned = false;
  std::vector<int> px4_quality;  ///< corrected, degraded, imu_only (empty: the defaults)
  std::string out;
  double duration_s = 0;  ///< 0 = until a signal
  std::string lidar_msg = "auto";
  bool best_effort = false;
  bool quiet = false;
  runtime::ImuThreadParams imu_thread = node::LiveNodeOptions{}.imu_thread;
};

std::string counters_json(const node::InputCounters& c) {
  return "{\"topic\": \"" + c.topic + "\", \"type\": \"" + c.ros_type +
         "\", \"received\": " + std::to_string(c.received) +
         ", \"accepted\": " + std::to_string(c.accepted) +
         ", \"rejected_decode\": " + std::to_string(c.rejected_decode) +
         ", \"rejected_inconsistent\": " + std::to_string(c.rejected_inconsistent) +
         ", \"rejected_non_finite\": " + std::to_string(c.rejected_non_finite) +
         ", \"rejected_oversized\": " + std::to_string(c.rejected_oversized) +
         ", \"rejected_unusable\": " + std::to_string(c.rejected_unusable) +
         ", \"dropped_points\": " + std::to_string(c.dropped_points) + "}";
}

std::string node_report_json(const node::NodeReport& r, const runtime::RunReport& run) {
  const node::OutputCounters& o = r.outputs;
  const runtime::LatencySummary& l = run.imu_to_publish;
  char latency[256];
  std::snprintf(latency, sizeof latency,
                "{\"count\": %llu, \"p50_us\": %.1f, \"p99_us\": %.1f, \"p999_us\": %.1f, "
                "\"max_us\": %.1f}",
                static_cast<unsigned long long>(l.count), l.p50_us, l.p99_us, l.p999_us, l.max_us);
  return "{\n  \"imu\": " + counters_json(r.imu) + ",\n  \"lidar\": " + counters_json(r.lidar) +
         ",\n  \"odometry_published\": " + std::to_string(o.odometry) +
         ",\n  \"paths_published\": " + std::to_string(o.paths) +
         ",\n  \"clouds_published\": " + std::to_string(o.clouds) +
         ",\n  \"px4_published\": " + std::to_string(o.px4) +
         ",\n  \"write_errors\": " + std::to_string(o.write_errors) +
         ",\n  \"diagnostics_published\": " + std::to_string(r.diagnostics_published) +
         ",\n  \"final_health\": \"" +
         (o.has_output ? std::string(flight::to_string(o.health)) : "none") +
         "\",\n  \"imu_arrival_to_publish\": " + latency + "\n}\n";
}

void print_inputs(const node::InputCounters& c) {
  std::printf("  %-16s %-34s received %llu, used %llu, rejected %llu", c.topic.c_str(),
              c.ros_type.empty() ? "(never discovered)" : c.ros_type.c_str(),
              static_cast<unsigned long long>(c.received),
              static_cast<unsigned long long>(c.accepted),
              static_cast<unsigned long long>(c.rejected()));
  if (!c.last_reject.empty()) std::printf(" (last: %s)", c.last_reject.c_str());
  std::printf("\n");
}

int run(const RunArgs& a) {
  StopSignal stop;  // first: every thread created from here on leaves SIGINT/SIGTERM to it
  io::ConfigLoadResult cfg =
      a.config.empty() ? io::load_default_config() : io::load_config_file(a.config);
  for (const std::string& w : cfg.warnings)
    std::fprintf(stderr, "frlio run: warning: %s\n", w.c_str());
  if (cfg.ok()) {
    for (std::string& e : cfg.config.validate()) cfg.errors.push_back(std::move(e));
  }
  if (!cfg.ok()) {
    for (const std::string& e : cfg.errors)
      std::fprintf(stderr, "frlio run: config error: %s\n", e.c_str());
    return 2;
  }
  node::LiveNodeOptions opt;
  opt.lidar_message = node::parse_lidar_message(a.lidar_msg).value_or(node::LidarMessage::kAuto);
  if (a.best_effort) opt.input_qos = dds::sensor_data_qos();
  opt.sink.px4 = a.px4;
  opt.sink.px4_options.world_is_north_aligned = a.px4_north_aligned;
  if (a.px4_quality.size() == 3) {
    opt.sink.px4_options.quality_corrected = static_cast<int8_t>(a.px4_quality[0]);
    opt.sink.px4_options.quality_degraded = static_cast<int8_t>(a.px4_quality[1]);
    opt.sink.px4_options.quality_imu_only = static_cast<int8_t>(a.px4_quality[2]);
  }
  opt.imu_thread = a.imu_thread;

  dds::ParticipantOptions p;
  p.domain_id = a.domain;
  p.localhost_only = a.localhost;
  p.network_interface = a.interface;
  dds::Participant participant(p);
  node::LiveNode live(participant, cfg.config, opt);
  std::printf(
      "frlio run: domain %u%s, %s + %s -> /odom /tf /path /cloud_registered /diagnostics%s\n",
      a.domain, a.localhost ? " (localhost)" : "", cfg.config.common.lid_topic.c_str(),
      cfg.config.common.imu_topic.c_str(), a.px4 ? " /fmu/in/vehicle_visual_odometry" : "");
  live.start();
  std::printf("frlio run: IMU thread: %s\n", live.imu_thread_setup().c_str());
  std::fflush(stdout);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next_print = start + std::chrono::seconds(1);
  while (!stop.requested()) {
    if (a.duration_s > 0 && Clock::now() - start >= std::chrono::duration<double>(a.duration_s)) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!a.quiet && Clock::now() >= next_print) {
      next_print += std::chrono::seconds(1);
      std::printf("%s\n", node::to_summary_line(live.status()).c_str());
      std::fflush(stdout);
    }
  }
  if (stop.requested()) {
    std::printf("frlio run: %s, shutting down\n",
                stop.signal_number() == SIGTERM ? "SIGTERM" : "SIGINT");
  }
  live.stop();
  const runtime::RunReport report = live.run_report();
  const node::NodeReport nr = live.node_report();
  std::printf("%s", runtime::to_markdown(report).c_str());
  print_inputs(nr.imu);
  print_inputs(nr.lidar);
  std::printf(
      "  published /odom %llu, /path %llu, /cloud_registered %llu, PX4 %llu; "
      "write errors %llu; final health %s\n",
      static_cast<unsigned long long>(nr.outputs.odometry),
      static_cast<unsigned long long>(nr.outputs.paths),
      static_cast<unsigned long long>(nr.outputs.clouds),
      static_cast<unsigned long long>(nr.outputs.px4),
      static_cast<unsigned long long>(nr.outputs.write_errors),
      nr.outputs.has_output ? std::string(flight::to_string(nr.outputs.health)).c_str() : "none");
  std::printf("  IMU received -> published: %s\n",
              runtime::to_string(report.imu_to_publish).c_str());
  if (!a.out.empty()) {
    std::filesystem::create_directories(a.out);
    std::ofstream(a.out + "/run_report.md") << runtime::to_markdown(report);
    std::ofstream(a.out + "/run_report.json") << runtime::to_json(report);
    std::ofstream(a.out + "/node_report.json") << node_report_json(nr, report);
    std::ofstream(a.out + "/config.yaml") << io::to_yaml(cfg.config);
    std::printf("  wrote %s/{run_report.md, run_report.json, node_report.json, config.yaml}\n",
                a.out.c_str());
  }
  if (nr.imu.received == 0) {
    std::fprintf(stderr, "frlio run: warning: nothing received on %s (domain, topic, QoS?)\n",
                 nr.imu.topic.c_str());
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "The live ROS 2 node: LiDAR + IMU from DDS in, IMU-rate /odom and friends out");
  cmd->add_option("--config,-c", args->config,
                  "YAML config (default: the built-in config/mid360.yaml)");
  cmd->add_option("--domain", args->domain, "DDS domain id (ROS_DOMAIN_ID)")
      ->check(CLI::Range(0, 232));
  cmd->add_flag("--localhost", args->localhost,
                "loopback only (like ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)");
  cmd->add_option("--interface", args->interface, "network interface to use, e.g. eth0");
  cmd->add_flag("--px4", args->px4,
                "also publish px4_msgs/VehicleOdometry on /fmu/in/vehicle_visual_odometry");
  cmd->add_flag("--px4-north-aligned", args->px4_north_aligned,
                "with --px4: the map x axis points east, send pose_frame NED (default FRD)");
  cmd->add_option("--px4-quality", args->px4_quality,
                  "with --px4: VehicleOdometry quality while corrected, degraded, imu_only "
                  "(default 100 50 50; invalid sends 0; EKF2_EV_QMIN drops lower values)")
      ->expected(3)
      ->check(CLI::Range(1, 100));
  cmd->add_option("--out,-o", args->out,
                  "write run_report.{md,json}, node_report.json and config.yaml here at exit");
  cmd->add_option("--duration", args->duration_s, "stop after this many seconds (0 = on signal)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lidar-msg", args->lidar_msg,
                  "LiDAR message type: auto (what the publisher advertises), config "
                  "(preprocess.lidar_type 1 = CustomMsg, else PointCloud2), custom, pointcloud2")
      ->check(CLI::IsMember({"auto", "config", "custom", "pointcloud2"}))
      ->capture_default_str();
  cmd->add_flag("--best-effort", args->best_effort,
                "subscribe the sensors best effort (matches reliable and best-effort drivers)");
  cmd->add_flag("--quiet,-q", args->quiet, "no status line every second");
  add_imu_thread_flags(cmd, args->imu_thread, "");
  cmd->callback([args, &status] {
    try {
      status.exit_code = run(*args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "frlio run: error: %s\n", e.what());
      status.exit_code = 1;
    }
  });
}

}  // namespace frlio::apps
