// Parameters of the runtimes (threaded and deterministic).
#pragma once

#include <cstddef>
#include <cstdint>

#include "flight/flight_params.hpp"

namespace frlio::runtime {

/// What is published as odometry.
enum class OutputMode {
  kImuRate,   ///< flight-ready: one output per IMU sample, propagated from the anchor
  kScanRate,  ///< FAST-LIO baseline: one output per scan at scan end, zero twist
};

/// SCHED_FIFO priorities, above the policy's minimum: the IMU thread above the thread that feeds
/// it (the bag player, the live node's IMU reader), so a push never has to wait for the feeder.
inline constexpr int kImuThreadFifoAboveMin = 10;
inline constexpr int kImuSourceFifoAboveMin = 5;

/// How the threaded runtime runs its IMU thread (one struct, so every entry point — replay, the
/// live node, the CLI — sets the same three things the same way).
struct ImuThreadParams {
  bool fifo = false;  ///< try SCHED_FIFO (needs root or CAP_SYS_NICE; a refusal is reported)
  int cpu = -1;       ///< >= 0: pin to this CPU
  /// > 0: the IMU thread sleeps until this long before the next sample is due (from the measured
  /// arrival period) and then polls the queue until the sample arrives, or until 4× this long
  /// after it is due, instead of blocking: a blocked thread's wake-up costs tens of µs (futex +
  /// scheduler; 50 µs median, ms at worst on a VM). CPU cost about window / period of one core
  /// when samples are on time (10 % at 500 µs and 200 Hz), more while they are late. 0 = block.
  int64_t spin_window_ns = 0;
  /// With a CPU (cpu >= 0): keep that CPU from idling while the runtime runs (CpuKeepAwake: a
  /// SCHED_IDLE spinner), so a wake-up of the IMU thread (or of the source sharing its CPU) never
  /// waits for the CPU to leave idle: on a VM a halted virtual CPU can take ms to run again. The
  /// CPU then never idles (power); other work loses nothing to the spinner.
  bool keep_cpu_awake = false;
};

struct RuntimeParams {
  OutputMode mode = OutputMode::kImuRate;
  flight::FlightParams flight;
  double path_rate_hz = 10.0;
  std::size_t path_max_poses = 36'000;  ///< one hour at 10 Hz; oldest dropped beyond
  std::size_t imu_queue_capacity = 4'000;
  std::size_t mapping_queue_capacity = 20'000;  ///< IMU + LiDAR messages waiting for mapping
  ImuThreadParams imu_thread;
  /// Deterministic runtime: an anchor becomes usable this long after max(scan end, the IMU time
  /// that completed the scan) — a modelled processing latency, so results are reproducible.
  int64_t modelled_latency_ns = 20'000'000;
  /// Deterministic runtime: use each scan's measured processing time instead (not reproducible).
  bool use_measured_latency = false;
};

}  // namespace frlio::runtime
