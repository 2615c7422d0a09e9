// `frlio replay BAG --out DIR [--config CFG]`: offline, deterministic LIO over a bag; with
// --flight the flight layer (IMU-rate odometry, deterministic anchor latency), with --realtime
// the threaded runtime fed by a player at the bag's recorded timing.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "commands.hpp"
#include "imu_thread_flags.hpp"
#include "io/config/config_yaml.hpp"
#include "io/config/default_config.hpp"
#include "output/flight_replay.hpp"
#include "pipeline/replay.hpp"

namespace frlio::apps {
namespace {

struct ReplayArgs {
  std::string bag;
  std::string config;
  std::string out;
  std::string lid_topic;
  std::string imu_topic;
  bool print_config = false;
  bool quiet = false;
  bool flight = false;    // through the flight runtime (deterministic)
  bool realtime = false;  // through the threaded runtime at recorded timing
  double rate = 1.0;
  std::string mode;         // imu_rate | scan_rate (overrides publish.mode)
  std::string propagation;  // single_step | integrated (overrides flight.propagation)
  double alpha = -1;        // overrides flight.alpha
  bool no_cloud = false;
  runtime::ImuThreadParams imu_thread = output::FlightReplayOptions{}.imu_thread;
  double player_spin_us = 200;
  bool player_fifo = true;
  std::optional<int> player_cpu;  // nothing: the IMU thread's CPU
};

/// Progress bar on stderr (redrawn in place on a terminal, a line per 10 % otherwise).
class ProgressBar {
 public:
  ProgressBar() : tty_(isatty(STDERR_FILENO) != 0) {}
  void update(double fraction, int64_t scans) {
    const int percent = static_cast<int>(fraction * 100.0 + 1e-9);
    if (tty_) {
      constexpr int kWidth = 40;
      const int filled = percent * kWidth / 100;
      std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %lld scans", filled,
                   "########################################", kWidth - filled, "", percent,
                   static_cast<long long>(scans));
      std::fflush(stderr);
    } else if (percent / 10 > last_decile_) {
      last_decile_ = percent / 10;
      std::fprintf(stderr, "replay: %3d%%  %lld scans\n", percent, static_cast<long long>(scans));
    }
  }
  void done() {
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_;
  int last_decile_ = -1;
};

int run_flight(const ReplayArgs& args, const io::FrlioConfig& config) {
  output::FlightReplayOptions opt;
  opt.bag_path = args.bag;
  opt.config = config;
  opt.out_dir = args.out;
  opt.realtime = args.realtime;
  opt.rate = args.rate;
  opt.record_clouds = !args.no_cloud;
  opt.imu_thread = args.imu_thread;
  opt.player_spin_tail_ns = static_cast<int64_t>(args.player_spin_us * 1e3);
  opt.player_fifo = args.player_fifo;
  opt.player_cpu = args.player_cpu;
  auto bar = std::make_shared<ProgressBar>();
  if (!args.quiet) opt.progress = [bar](double f) { bar->update(f, 0); };
  opt.log = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  const flight::FlightParams fp = output::runtime_params(config).flight;
  std::printf(
      "flight layer: %s, %s propagation, alpha %.3f (EMA cutoff %.2f Hz at 200 Hz)\n",
      config.publish.mode == io::PublishMode::kScanRate ? "scan_rate (baseline)" : "imu_rate",
      fp.propagation == flight::PropagationMode::kSingleStep ? "single_step" : "integrated",
      fp.alpha, flight::ema_cutoff_hz(fp.alpha, 200.0));
  const runtime::RunReport report = output::run_flight_replay(opt);
  if (!args.quiet) bar->done();
  std::printf("%s", runtime::to_markdown(report).c_str());
  std::printf(
      "  wrote %s/{odometry.tum, odometry.csv, scans.tum, bag/, run_report.md, run_report.json, "
      "config.yaml}\n",
      args.out.c_str());
  if (report.pipeline.scans_processed == 0) {
    std::fprintf(stderr,
                 "frlio replay: error: no scan was processed (check topics and time sync)\n");
    return 1;
  }
  return 0;
}

int run(const ReplayArgs& args) {
  io::ConfigLoadResult cfg =
      args.config.empty() ? io::load_default_config() : io::load_config_file(args.config);
  for (const std::string& w : cfg.warnings)
    std::fprintf(stderr, "frlio replay: warning: %s\n", w.c_str());
  if (!args.lid_topic.empty()) cfg.config.common.lid_topic = args.lid_topic;
  if (!args.imu_topic.empty()) cfg.config.common.imu_topic = args.imu_topic;
  if (cfg.ok()) {
    for (std::string& e : cfg.config.validate()) cfg.errors.push_back(std::move(e));
  }
  if (!cfg.ok()) {
    for (const std::string& e : cfg.errors)
      std::fprintf(stderr, "frlio replay: config error: %s\n", e.c_str());
    return 2;
  }
  if (!args.mode.empty())
    cfg.config.publish.mode =
        args.mode == "scan_rate" ? io::PublishMode::kScanRate : io::PublishMode::kImuRate;
  if (!args.propagation.empty())
    cfg.config.flight.propagation = args.propagation == "single_step"
                                        ? io::PropagationMode::kSingleStep
                                        : io::PropagationMode::kIntegrated;
  if (args.alpha > 0) cfg.config.flight.alpha = args.alpha;
  if (args.print_config) std::printf("%s", io::to_yaml(cfg.config).c_str());
  if (args.flight || args.realtime) return run_flight(args, cfg.config);

  pipeline::ReplayOptions opt;
  opt.bag_path = args.bag;
  opt.config = cfg.config;
  opt.out_dir = args.out;
  auto bar = std::make_shared<ProgressBar>();
  if (!args.quiet) opt.progress = [bar](double f, int64_t scans) { bar->update(f, scans); };
  const pipeline::ReplaySummary s = pipeline::run_replay(opt);
  if (!args.quiet) bar->done();
  std::printf("%s", pipeline::format_summary(s).c_str());
  std::printf("  wrote %s/{trajectory.tum, scans.csv%s, config.yaml, summary.txt}\n",
              args.out.c_str(), cfg.config.pcd_save.pcd_save_en ? ", map.pcd" : "");
  for (size_t i = 0; i < s.issues.size() && i < 10; ++i) {
    std::fprintf(stderr, "frlio replay: bag issue: %s\n", s.issues[i].c_str());
  }
  if (s.issues.size() > 10)
    std::fprintf(stderr, "frlio replay: ... %zu more bag issues\n", s.issues.size() - 10);
  if (s.scans == 0) {
    std::fprintf(stderr,
                 "frlio replay: error: no scan was processed (check topics and time sync)\n");
    return 1;
  }
  return 0;
}

}  // namespace

void add_replay_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Run the LIO offline over a bag (single thread, as fast as possible); writes the scan-rate "
      "trajectory (TUM, IMU frame), the map (PCD), a per-scan CSV and a summary");
  cmd->add_option("bag", args->bag, "Bag: rosbag2 directory, .db3, .mcap or ROS 1 .bag")
      ->required();
  cmd->add_option("--out,-o", args->out, "Output directory (created)")->required();
  cmd->add_option("--config,-c", args->config,
                  "YAML config (default: the built-in config/mid360.yaml)");
  cmd->add_option("--lid-topic", args->lid_topic, "Override common.lid_topic");
  cmd->add_option("--imu-topic", args->imu_topic, "Override common.imu_topic");
  cmd->add_flag("--print-config", args->print_config,
                "Print the effective config (YAML) before running");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar");
  cmd->add_flag("--flight", args->flight,
                "Through the flight layer (IMU-rate odometry; anchors usable after a modelled "
                "latency, reproducible): writes odometry.tum/.csv, an output bag and a run report");
  cmd->add_flag("--realtime", args->realtime,
                "Through the threaded runtime, fed by a player at the bag's recorded timing");
  cmd->add_option("--rate", args->rate, "Playback speed factor with --realtime")
      ->capture_default_str();
  cmd->add_option("--mode", args->mode,
                  "Odometry output: imu_rate (flight-ready) or scan_rate (FAST-LIO baseline)")
      ->check(CLI::IsMember({"imu_rate", "scan_rate"}));
  cmd->add_option("--propagation", args->propagation,
                  "Flight propagation: integrated or single_step (paper eqs. 1-4)")
      ->check(CLI::IsMember({"integrated", "single_step"}));
  cmd->add_option("--alpha", args->alpha, "EMA/SLERP factor (overrides flight.alpha)")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_flag("--no-cloud", args->no_cloud, "Do not record /cloud_registered in the output bag");
  add_imu_thread_flags(cmd, args->imu_thread, "With --realtime: ");
  cmd->add_option("--player-spin-us", args->player_spin_us,
                  "With --realtime: the bag player polls this long before each message is due "
                  "(sensor-clock precision; 0 = sleep only)")
      ->check(CLI::Range(0.0, 5000.0))
      ->capture_default_str();
  cmd->add_flag("--player-fifo,!--no-player-fifo", args->player_fifo,
                "With --realtime: run the bag player under SCHED_FIFO (default, below the IMU "
                "thread), so machine load does not delay the arrivals: it stands in for a sensor's "
                "clock");
  cmd->add_option("--player-cpu", args->player_cpu,
                  "With --realtime: pin the bag player to this CPU (-1 = not pinned); on the IMU "
                  "thread's CPU (the default), a sample wakes the blocked IMU thread without a "
                  "cross-CPU wake-up")
      ->check(CLI::Range(-1, 1023))
      ->default_str("the IMU thread's CPU");
  cmd->callback([args, &status] {
    try {
      status.exit_code = run(*args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "frlio replay: error: %s\n", e.what());
      status.exit_code = 1;
    }
  });
}

}  // namespace frlio::apps
