// What a run measured: outputs vs IMU samples, latency and interval distributions, scan timings.
#pragma once

#include <cstdint>
#include <string>

#include "flight/forward_propagator.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "runtime/latency_histogram.hpp"

namespace frlio::runtime {

/// A thread's (or the process's) page faults and context switches (getrusage), or a difference.
struct ThreadUsage {
  long minor_faults = 0;          ///< page faults served without I/O (first touch of fresh memory)
  long major_faults = 0;          ///< page faults that read from disk
  long voluntary_switches = 0;    ///< blocked (waits, sleeps)
  long involuntary_switches = 0;  ///< preempted by another task
  double cpu_s = 0;               ///< user + system CPU time
  /// The calling thread's counters so far.
  [[nodiscard]] static ThreadUsage now();
  [[nodiscard]] ThreadUsage operator-(const ThreadUsage& earlier) const;
};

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
  LatencySummary imu_wait_polled;   ///< imu_wait of samples taken by polling (tail: stalls)
  LatencySummary imu_wait_blocked;  ///< imu_wait of samples taken after a blocking wait
  LatencySummary imu_processing;    ///< its second part: taken → sink returned
  LatencySummary imu_anchor;        ///< take + apply a new anchor (each one taken)
  LatencySummary imu_propagate;     ///< processing stage: propagate + filter (on_imu)
  LatencySummary imu_sink;          ///< processing stage: OutputSink::on_odometry (record/publish)
  ThreadUsage imu_thread_usage;     ///< of the IMU thread over the run (threaded runs)
  LatencySummary publish_interval;  ///< wall time between consecutive publishes
  /// IMU-rate threaded runs, over the same pairs of consecutive outputs: the wall time between
  /// their samples' arrivals (the source's own timing, e.g. a late bag player), and the mean and
  /// σ of (publish interval − arrival interval), the part of the spread the runtime adds.
  LatencySummary arrival_interval;
  double interval_added_mean_us = 0, interval_added_stddev_us = 0;
  /// Replays through a bag player (PlayerStats), µs, −1 when not known: the σ of the IMU intervals
  /// the bag schedules and the σ the player's wake-ups add to them; with the line above they
  /// account for the publish-interval σ.
  double source_schedule_interval_stddev_us = -1, source_wakeup_added_stddev_us = -1;
  LatencySummary anchor_handover;  ///< mapping thread publish → IMU thread take
  LatencySummary scan_total;       ///< per-scan processing (preprocess + estimator)
  flight::PropagatorCounters propagator;
  uint32_t resets = 0;  ///< the propagator's reset counter at the end (discontinuities published)
  pipeline::PipelineStats pipeline;
  double wall_s = 0;
  long peak_rss_kb = 0;
  bool imu_thread_pinned = false;
  bool imu_thread_fifo = false;
  bool cpu_kept_awake = false;  ///< the IMU thread's CPU kept from idling (keep_cpu_awake)
  uint64_t imu_polled = 0;      ///< IMU samples taken by polling (imu_thread.spin_window_ns > 0)
  /// Anchors applied between samples (when polling starts, or a blocked IMU thread is woken for
  /// one), off any sample's latency path.
  uint64_t anchors_while_waiting = 0;
  std::string notes;  ///< e.g. "SCHED_FIFO not permitted"
};

/// Markdown table of the report.
[[nodiscard]] std::string to_markdown(const RunReport& report);
/// JSON object of the report.
[[nodiscard]] std::string to_json(const RunReport& report);
/// Peak resident set size of this process, kB (getrusage).
[[nodiscard]] long peak_rss_kb();

}  // namespace frlio::runtime
