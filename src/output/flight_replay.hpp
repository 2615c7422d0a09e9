// A bag through the flight-ready runtime: realtime (player thread + threaded runtime, the paper's
// replay experiment) or deterministic (modelled anchor latency, reproducible); outputs written.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "io/config/frlio_config.hpp"
#include "runtime/realtime_threads.hpp"
#include "runtime/run_report.hpp"
#include "runtime/runtime_params.hpp"

namespace frlio::output {

struct FlightReplayOptions {
  std::string bag_path;
  io::FrlioConfig config;
  std::string out_dir;
  bool realtime = false;  ///< play at recorded timing into the threaded runtime
  double rate = 1.0;      ///< realtime speed factor
  bool record_clouds = true;
  /// realtime: SCHED_FIFO when permitted, pinned to the last CPU together with the player, and
  /// blocking between samples: a push then wakes the IMU thread on the CPU it runs on. Waking a
  /// thread on another (idle) CPU costs 50 µs median and up to ms on a VM; polling around each
  /// expected arrival instead (spin_window_ns > 0) costs ~10 % of a core and still misses late
  /// arrivals (docs/RESULTS.md, session 6).
  runtime::ImuThreadParams imu_thread{
      .fifo = true, .cpu = runtime::last_allowed_cpu(), .spin_window_ns = 0};
  int64_t player_spin_tail_ns = 200'000;  ///< realtime: the player polls this long before a due
                                          ///< message instead of sleeping
  /// realtime: the player thread under SCHED_FIFO when permitted (it stands in for a sensor's
  /// clock, which machine load does not delay).
  bool player_fifo = true;
  /// realtime: the player's CPU; nothing = the IMU thread's (imu_thread.cpu), -1 = not pinned.
  std::optional<int> player_cpu;
  std::function<void(double)> progress;
  /// realtime: gets one line about how the real-time threads run, once they do.
  std::function<void(const std::string&)> log;
};

/// The runtime parameters a configuration asks for (publish.mode, flight.*, publish.path_rate_hz).
[[nodiscard]] runtime::RuntimeParams runtime_params(const io::FrlioConfig& config);

/// Whether the outputs (odometry and clouds) are levelled by the estimated gravity:
/// flight.level_output, in imu_rate mode (the scan_rate baseline is FAST-LIO's map frame), with a
/// gravity-aligned init (init.gravity_align false asks for FAST-LIO's frame, the IMU's first
/// attitude, and gets it).
[[nodiscard]] bool levels_outputs(const io::FrlioConfig& config);

/// Runs the replay and writes odometry.tum/.csv, scans.tum, bag/, run_report.{md,json} and
/// config.yaml into out_dir. Throws io::BagError / std::runtime_error naming the problem.
runtime::RunReport run_flight_replay(const FlightReplayOptions& options);

}  // namespace frlio::output
