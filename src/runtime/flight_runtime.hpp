// The threaded runtime a live sensor (or the realtime bag player) feeds: a dedicated IMU thread
// producing IMU-rate odometry, a mapping thread running the LIO pipeline, and a path thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "flight/forward_propagator.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "runtime/anchor_exchange.hpp"
#include "runtime/bounded_queue.hpp"
#include "runtime/cpu_keep_awake.hpp"
#include "runtime/latency_histogram.hpp"
#include "runtime/output_sink.hpp"
#include "runtime/path_builder.hpp"
#include "runtime/run_report.hpp"
#include "runtime/running_moments.hpp"
#include "runtime/runtime_params.hpp"
#include "runtime/scan_outputs.hpp"

namespace frlio::runtime {

/// Threads and what they touch:
///  - source threads call push_imu / push_lidar (a queue push: a short lock, never blocked by
///    processing);
///  - the IMU thread takes a new anchor if one was
///    published (version check without a lock, a sub-µs copy under one), propagates, calls
///    OutputSink::on_odometry, and then forwards the sample to the mapping queue;
///  - the mapping thread owns the LioPipeline: accumulation, preprocessing (outside any lock
///    shared with the IMU path), the IMU/LiDAR sync and the IESKF; it publishes anchors;
///  - the path thread appends the newest pose at path_rate_hz and calls OutputSink::on_path.
class FlightRuntime {
 public:
  FlightRuntime(const pipeline::PipelineParams& pipeline_params, const RuntimeParams& params,
                OutputSink& sink);
  ~FlightRuntime();
  FlightRuntime(const FlightRuntime&) = delete;
  FlightRuntime& operator=(const FlightRuntime&) = delete;

  /// Starts the threads; returns once the IMU thread has applied its scheduling (FIFO, CPU).
  void start();
  /// After start(): how the IMU thread runs, for a log line, e.g. "SCHED_FIFO priority 11, polls
  /// from 500 µs before each expected sample" or "normal scheduling, ... (SCHED_FIFO not
  /// permitted (...))".
  [[nodiscard]] std::string imu_thread_setup() const;
  /// Thread-safe. `arrival_wall_ns` (wall_now_ns() clock) is when the source received the sample:
  /// the start of the IMU arrival → publish latency, handed on to OutputSink::on_odometry.
  void push_imu(const core::ImuSample& sample, int64_t arrival_wall_ns);
  /// Thread-safe.
  void push_lidar(core::LidarPacket packet);
  /// Drains every queue, finishes the pipeline (flushes the last scan) and joins the threads.
  void stop();
  /// Valid after stop().
  [[nodiscard]] RunReport report() const;

 private:
  struct TimedImu {
    core::ImuSample sample;
    int64_t arrival_wall_ns = 0;
  };
  using MappingMessage = std::variant<core::ImuSample, core::LidarPacket>;

  void imu_loop();
  /// The next sample (blocking, or sleep-then-poll around its expected arrival); nothing when the
  /// queue is closed and drained, or after an idle timeout.
  std::optional<TimedImu> next_imu();
  void learn_arrival_schedule(int64_t arrival_wall_ns);
  /// IMU thread: hands a newer anchor to the propagator; false when there is none.
  bool apply_new_anchor();
  void mapping_loop();
  void path_loop();
  void on_scan(const pipeline::ScanOutput& scan);
  void configure_imu_thread();

  RuntimeParams params_;
  OutputSink& sink_;
  std::unique_ptr<pipeline::LioPipeline> pipeline_;  // mapping thread only
  flight::ForwardPropagator propagator_;             // IMU thread only
  BoundedQueue<TimedImu> imu_queue_;
  BoundedQueue<MappingMessage> mapping_queue_;
  AnchorExchange anchors_;
  std::atomic<bool> imu_done_{false};
  std::atomic<bool> running_{false};
  std::thread imu_thread_, mapping_thread_, path_thread_;
  std::unique_ptr<CpuKeepAwake> keep_awake_;  // while running, with imu_thread.keep_cpu_awake

  std::mutex latest_mutex_;  // newest output for the path thread (a copy of 3 vectors)
  std::optional<PathPose> latest_pose_;
  PathBuilder path_;  // path thread only

  // Measurements (each written by one thread, read after join).
  LatencyHistogram imu_to_publish_, publish_interval_, anchor_handover_, scan_total_;
  // Between the same consecutive published samples: their arrival interval (the source's timing)
  // and, in µs, the publish interval minus it (the spread the runtime adds; signed).
  LatencyHistogram arrival_interval_;
  RunningMoments interval_added_us_;
  LatencyHistogram imu_wait_, imu_processing_;  // arrival → taken, taken → published
  // Stages: applying a new anchor (each time one is taken, on a sample's path or between samples),
  // propagate + filter (ForwardPropagator::on_imu), sink (OutputSink::on_odometry).
  LatencyHistogram imu_anchor_, imu_propagate_, imu_sink_;
  LatencyHistogram imu_wait_polled_, imu_wait_blocked_;  // the wait, split by how it ended
  bool taken_by_polling_ = false;                        // IMU thread: how next_imu() got it
  ThreadUsage imu_thread_usage_;  // the IMU thread's page faults and context switches
  int64_t last_publish_wall_ns_ = 0;
  int64_t last_published_arrival_ns_ = 0;  // IMU thread: arrival stamp of the last output
  int64_t last_arrival_wall_ns_ = 0;  // IMU thread: arrival-period estimate for the poll window
  double arrival_period_ns_ = 0;
  int64_t scheduled_arrival_ns_ = 0;  // where the last sample should have arrived
  int late_in_a_row_ = 0;
  uint64_t polled_ = 0;          // samples taken while polling (not woken from a blocking wait)
  uint64_t anchor_version_ = 0;  // IMU thread: the last anchor taken
  uint64_t anchors_while_waiting_ = 0;  // anchors applied between samples, not on a sample's path
  uint64_t imu_after_anchor_ = 0;
  uint64_t outputs_ = 0;
  uint64_t paths_ = 0;
  int64_t start_wall_ns_ = 0;
  double wall_s_ = 0;
  bool pinned_ = false, fifo_ = false;
  bool kept_awake_ = false;  // the CPU keep-awake ran (set in start(), before the threads)
  int fifo_priority_ = 0;
  std::string notes_;
  std::mutex baseline_mutex_;  // scan_rate mode: the mapping thread publishes odometry
};

/// Monotonic wall clock, ns.
[[nodiscard]] int64_t wall_now_ns();

}  // namespace frlio::runtime
