// The seam between the runtime and whatever consumes its outputs (files, a bag, DDS, PX4).
#pragma once

#include <cstdint>
#include <vector>

#include "flight/flight_output.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "runtime/path_builder.hpp"

namespace frlio::runtime {

class OutputSink {
 public:
  virtual ~OutputSink() = default;
  /// Odometry: at IMU rate on the IMU thread (keep it short: no file I/O, no big allocations), or
  /// once per scan on the mapping thread in scan_rate mode. `arrival_wall_ns` is when the IMU
  /// sample behind `out` was handed to fr-lio (the push_imu stamp, wall_now_ns() clock), for
  /// latency accounting; 0 when no single sample is behind it (scan-rate baseline, deterministic
  /// runtime).
  virtual void on_odometry(const flight::FlightOutput& out, int64_t arrival_wall_ns) = 0;
  /// The throttled trajectory, on the path thread.
  virtual void on_path(const std::vector<PathPose>& poses) { (void)poses; }
  /// Every processed scan (state, covariance, timings, registered points), on the mapping thread.
  virtual void on_scan(const pipeline::ScanOutput& scan) { (void)scan; }
};

}  // namespace frlio::runtime
