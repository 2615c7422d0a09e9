// What a run measured: outputs vs IMU samples, latency and interval distributions, scan timings.
#pragma once

#include <cstdint>
#include <string>

#include "flight/forward_propagator.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "runtime/latency_histogram.hpp"

namespace frlio::runtime {

struct RunReport {
  bool threaded = false;
  uint64_t imu_samples = 0;             ///< delivered to the runtime
  uint64_t imu_after_first_anchor = 0;  ///< samples that could have produced an output
  uint64_t outputs = 0;                 ///< odometry outputs published
  uint64_t missed = 0;                  ///< imu_after_first_anchor − outputs (IMU-rate mode)
  uint64_t imu_queue_dropped = 0;
  uint64_t mapping_queue_dropped = 0;
  uint64_t paths_published = 0;
  LatencySummary imu_to_publish;    ///< IMU arrival → sink returned (threaded runs)
  LatencySummary imu_wait;          ///< its first part: arrival → taken by the IMU thread
  LatencySummary imu_processing;    ///< its second part: taken → sink returned
  LatencySummary publish_interval;  ///< wall time between consecutive publishes
  LatencySummary anchor_handover;   ///< mapping thread publish → IMU thread take
  LatencySummary scan_total;        ///< per-scan processing (preprocess + estimator)
  flight::PropagatorCounters propagator;
  uint32_t resets = 0;  ///< the propagator's reset counter at the end (discontinuities published)
  pipeline::PipelineStats pipeline;
  double wall_s = 0;
  long peak_rss_kb = 0;
  bool imu_thread_pinned = false;
  bool imu_thread_fifo = false;
  uint64_t imu_polled = 0;  ///< IMU samples taken by polling (imu_spin_window_ns > 0)
  std::string notes;        ///< e.g. "SCHED_FIFO not permitted"
};

/// Markdown table of the report.
[[nodiscard]] std::string to_markdown(const RunReport& report);
/// JSON object of the report.
[[nodiscard]] std::string to_json(const RunReport& report);
/// Peak resident set size of this process, kB (getrusage).
[[nodiscard]] long peak_rss_kb();

}  // namespace frlio::runtime
