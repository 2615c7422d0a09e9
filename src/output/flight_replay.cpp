// run_flight_replay: wiring of BagSource → runtime → RecordingSink.
#include "output/flight_replay.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "io/config/config_yaml.hpp"
#include "output/recording_sink.hpp"
#include "pipeline/bag_source.hpp"
#include "pipeline/config_bridge.hpp"
#include "runtime/bag_player.hpp"
#include "runtime/deterministic_runtime.hpp"
#include "runtime/flight_runtime.hpp"

namespace frlio::output {

runtime::RuntimeParams runtime_params(const io::FrlioConfig& config) {
  runtime::RuntimeParams p;
  p.mode = config.publish.mode == io::PublishMode::kScanRate ? runtime::OutputMode::kScanRate
                                                             : runtime::OutputMode::kImuRate;
  p.path_rate_hz = config.publish.path_rate_hz;
  p.flight = config.flight;  // the config section is the flight layer's own struct
  p.flight.level_output = levels_outputs(config);
  p.flight.gyr_cov = config.estimator.imu_noise.gyr_cov;
  p.flight.acc_cov = config.estimator.imu_noise.acc_cov;
  return p;
}

bool levels_outputs(const io::FrlioConfig& config) {
  return config.flight.level_output && config.estimator.init.gravity_align &&
         config.publish.mode == io::PublishMode::kImuRate;
}

runtime::RunReport run_flight_replay(const FlightReplayOptions& options) {
  const io::FrlioConfig& cfg = options.config;
  const pipeline::PipelineParams pipeline_params = pipeline::pipeline_params(cfg);
  runtime::RuntimeParams params = runtime_params(cfg);
  params.imu_thread = options.imu_thread;
  pipeline::BagSource source(options.bag_path, cfg.common.lid_topic, cfg.common.imu_topic,
                             pipeline::point_time_policy(cfg.preprocess));
  RecordingOptions rec_options;
  rec_options.frames.odom = cfg.publish.odom_frame;
  rec_options.frames.body = cfg.publish.body_frame;
  rec_options.record_clouds = options.record_clouds;
  rec_options.level_clouds = levels_outputs(cfg);
  rec_options.wall_times = options.realtime;
  // One output per IMU sample at most (without an index count, assume up to 400 Hz), capped so a
  // damaged index cannot ask for more than ~230 MB up front (22 min at 200 Hz).
  constexpr double kMaxPrefaulted = 1 << 18;
  const double expected =
      source.imu_message_count() > 0
          ? static_cast<double>(source.imu_message_count())
          : std::max(0.0, static_cast<double>(source.duration_ns()) * 1e-9 * 400.0);
  rec_options.expected_outputs = static_cast<std::size_t>(std::min(expected, kMaxPrefaulted)) + 1;
  RecordingSink sink(rec_options);

  runtime::RunReport report;
  if (options.realtime) {
    runtime::FlightRuntime rt(pipeline_params, params, sink);
    rt.start();
    const int player_cpu = options.player_cpu.value_or(options.imu_thread.cpu);
    if (options.log) {
      options.log("IMU thread: " + rt.imu_thread_setup() + "; player: " +
                  (options.player_fifo ? "SCHED_FIFO requested (below the IMU thread)"
                                       : "normal scheduling") +
                  (player_cpu >= 0 ? ", on CPU " + std::to_string(player_cpu) : ""));
    }
    runtime::PlayerOptions player_options;
    player_options.rate = options.rate;
    player_options.spin_tail_ns = options.player_spin_tail_ns;
    player_options.fifo = options.player_fifo;
    player_options.cpu = player_cpu;
    player_options.progress = options.progress;
    const runtime::PlayerStats player = runtime::play_bag(source, rt, player_options);
    rt.stop();
    report = rt.report();
    report.source_schedule_interval_stddev_us = player.imu_schedule_interval_stddev_us;
    report.source_wakeup_added_stddev_us = player.imu_wakeup_added_stddev_us;
    char note[200];
    std::snprintf(note, sizeof(note),
                  "player%s: %lld messages, %.1f %% pushed > 50 µs late, max %.2f ms late; ",
                  player.fifo ? " (SCHED_FIFO)" : "", static_cast<long long>(player.messages),
                  100.0 * player.late_fraction, player.max_lateness_ms);
    report.notes += note;
    if (!player.notes.empty()) report.notes += player.notes + "; ";
  } else {
    runtime::DeterministicRuntime rt(pipeline_params, params, sink);
    pipeline::SourceMessage msg;
    int64_t n = 0;
    while (source.next(msg)) {
      if (msg.kind == pipeline::SourceMessage::Kind::kImu) {
        rt.push_imu(msg.imu);
      } else {
        rt.push_lidar(msg.lidar);
      }
      if (options.progress && (++n % 2000) == 0) options.progress(source.progress());
    }
    rt.finish();
    report = rt.report();
  }
  std::filesystem::create_directories(options.out_dir);
  sink.write(options.out_dir);
  std::ofstream(options.out_dir + "/run_report.md") << runtime::to_markdown(report);
  std::ofstream(options.out_dir + "/run_report.json") << runtime::to_json(report);
  std::ofstream(options.out_dir + "/config.yaml") << io::to_yaml(cfg);
  return report;
}

}  // namespace frlio::output
