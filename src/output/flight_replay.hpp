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
  bool imu_thread_fifo = false;    ///< realtime: SCHED_FIFO for the IMU thread (needs privileges)
  int imu_thread_cpu = -1;         ///< realtime: pin the IMU thread to this CPU
  int64_t imu_spin_window_ns = 0;  ///< realtime: IMU thread polls ± this around arrivals
  int64_t player_spin_tail_ns = 200'000;  ///< realtime: the player polls this long before a due
                                          ///< message instead of sleeping
  bool player_fifo = false;  ///< realtime: the player thread under SCHED_FIFO (a sensor's clock)
  std::function<void(double)> progress;
};

/// The runtime parameters a configuration asks for (publish.mode, flight.*, publish.path_rate_hz).
[[nodiscard]] runtime::RuntimeParams runtime_params(const io::FrlioConfig& config);

/// Runs the replay and writes odometry.tum/.csv, scans.tum, bag/, run_report.{md,json} and
/// config.yaml into out_dir. Throws io::BagError / std::runtime_error naming the problem.
runtime::RunReport run_flight_replay(const FlightReplayOptions& options);

}  // namespace frlio::output
