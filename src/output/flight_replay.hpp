// A bag through the flight-ready runtime: realtime (player thread + threaded runtime, the paper's
// replay experiment) or deterministic (modelled anchor latency, reproducible); outputs written.
#pragma once

#include <functional>
#include <string>

#include "io/config/frlio_config.hpp"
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
  /// realtime: SCHED_FIFO when permitted, and polling ±500 µs around each expected arrival: a
  /// wake-up from a sleep is 50 µs median and up to ms late on a VM; ±500 µs took 98 % of the
  /// samples by polling here, for ~10 % of one core.
  runtime::ImuThreadParams imu_thread{.fifo = true, .cpu = -1, .spin_window_ns = 500'000};
  int64_t player_spin_tail_ns = 200'000;  ///< realtime: the player polls this long before a due
                                          ///< message instead of sleeping
  /// realtime: the player thread under SCHED_FIFO when permitted (it stands in for a sensor's
  /// clock, which machine load does not delay).
  bool player_fifo = true;
  std::function<void(double)> progress;
  /// realtime: gets one line about how the real-time threads run, once they do.
  std::function<void(const std::string&)> log;
};

/// The runtime parameters a configuration asks for (publish.mode, flight.*, publish.path_rate_hz).
[[nodiscard]] runtime::RuntimeParams runtime_params(const io::FrlioConfig& config);

/// Runs the replay and writes odometry.tum/.csv, scans.tum, bag/, run_report.{md,json} and
/// config.yaml into out_dir. Throws io::BagError / std::runtime_error naming the problem.
runtime::RunReport run_flight_replay(const FlightReplayOptions& options);

}  // namespace frlio::output
