// What the live node reports about itself (inputs, outputs, health, latency) and its
// diagnostic_msgs/DiagnosticArray form, readable with `ros2 topic echo /diagnostics` or
// rqt_runtime_monitor.
#pragma once

#include <cstdint>
#include <string>

#include "io/msg/diagnostic.hpp"
#include "node/dds_output_sink.hpp"
#include "runtime/latency_histogram.hpp"

namespace frlio::node {

/// One subscribed input topic.
struct InputCounters {
  std::string topic;
  std::string ros_type;   ///< "" while waiting to discover the type (auto mode)
  uint64_t received = 0;  ///< samples taken from DDS
  uint64_t accepted = 0;  ///< pushed into the runtime
  uint64_t rejected_decode = 0;
  uint64_t rejected_inconsistent = 0;  ///< e.g. CustomMsg point_num != points
  uint64_t rejected_non_finite = 0;
  uint64_t rejected_oversized = 0;
  uint64_t rejected_unusable = 0;  ///< converts to no usable point
  uint64_t dropped_points = 0;     ///< non-finite points dropped inside used messages
  std::string last_reject;
  int32_t publishers = 0;  ///< matched writers
  int32_t incompatible_qos = 0;
  std::string incompatible_policy;
  [[nodiscard]] uint64_t rejected() const {
    return rejected_decode + rejected_inconsistent + rejected_non_finite + rejected_oversized +
           rejected_unusable;
  }
};

struct NodeStatus {
  double window_s = 0;  ///< span the rates and latencies cover
  InputCounters imu, lidar;
  OutputCounters outputs;
  double imu_rate_hz = 0, lidar_rate_hz = 0, odom_rate_hz = 0;
  runtime::LatencySummary latency;  ///< IMU received → /odom written, over the window
};

/// The status as diagnostic_msgs: "frlio: odometry" (level from health: OK corrected, WARN
/// imu_only, ERROR invalid, STALE without output) and "frlio: inputs" (WARN on rejects in the
/// window is left to the reader: counters are totals; ERROR when nothing is matched).
[[nodiscard]] io::msg::DiagnosticArray to_diagnostics(const NodeStatus& status, int64_t stamp_ns,
                                                      const std::string& hardware_id);

/// One line for a terminal, e.g. "odom 200.0 Hz corrected | imu 200.0 Hz | lidar 100.0 Hz | ...".
[[nodiscard]] std::string to_summary_line(const NodeStatus& status);

}  // namespace frlio::node
