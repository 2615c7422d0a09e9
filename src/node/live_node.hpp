// The live ROS 2 node: subscribes the LiDAR and IMU topics on DDS, feeds the flight runtime and
// publishes its outputs through DdsOutputSink, plus /diagnostics about once a second.
//
// Threads: an IMU reader (take → convert → push_imu, nothing else, so IMU samples never wait
// behind scan processing), a LiDAR reader (discovery in auto mode, take → convert → push_lidar),
// a diagnostics thread, and the runtime's own IMU / mapping / path threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "io/config/frlio_config.hpp"
#include "node/dds_output_sink.hpp"
#include "node/node_status.hpp"
#include "node/sensor_inputs.hpp"
#include "runtime/flight_runtime.hpp"
#include "runtime/run_report.hpp"

namespace frlio::node {

/// Which message the LiDAR topic carries.
enum class LidarMessage {
  kAuto,         ///< whatever type the topic's publisher advertises (waits for discovery)
  kFromConfig,   ///< preprocess.lidar_type 1 (Livox) → CustomMsg, else PointCloud2
  kCustomMsg,    ///< livox_ros_driver2/msg/CustomMsg
  kPointCloud2,  ///< sensor_msgs/msg/PointCloud2
};

struct LiveNodeOptions {
  LidarMessage lidar_message = LidarMessage::kAuto;
  /// Reader QoS of both inputs. Reliable (the Livox driver's default) matches reliable writers
  /// only; best effort (sensor-data profile) matches both kinds.
  dds::QosProfile input_qos = dds::ros_default_qos();
  /// Reader history (keep last) per input, overriding input_qos.depth. The reader's cache is ours
  /// to size (it does not affect matching); ROS's 10 would be 50 ms of IMU, which a reader thread
  /// starved for a moment on a loaded 2-core computer overruns and loses samples.
  int32_t imu_history_depth = 400;    ///< 2 s at 200 Hz
  int32_t lidar_history_depth = 100;  ///< 1 s of 100 Hz packets
  InputLimits limits;
  SinkOptions sink;  ///< frames default to the config's publish.odom_frame / body_frame
  std::string diagnostics_topic = "/diagnostics";
  double diagnostics_period_s = 1.0;
  /// SCHED_FIFO for the runtime's IMU thread when permitted (a refusal: normal scheduling, said
  /// by imu_thread_setup() and the run report); blocking between samples (DDS arrivals jitter).
  /// With a CPU (cpu >= 0) the node's IMU reader is pinned there too (under SCHED_FIFO below the
  /// IMU thread, with `fifo`), so its push wakes the IMU thread on the same CPU (no cross-CPU
  /// wake-up on the latency path).
  runtime::ImuThreadParams imu_thread{.fifo = true, .cpu = -1, .spin_window_ns = 0};
  /// Also receives every runtime output after the DDS write (tests, recording). Not owned.
  runtime::OutputSink* observer = nullptr;
};

/// Everything counted over the node's life (after stop()).
struct NodeReport {
  InputCounters imu, lidar;
  OutputCounters outputs;
  uint64_t diagnostics_published = 0;
};

class LiveNode {
 public:
  /// Creates every DDS entity (throws dds::DdsError naming the problem). `participant` must
  /// outlive the node.
  LiveNode(dds::Participant& participant, const io::FrlioConfig& config,
           const LiveNodeOptions& options = {});
  ~LiveNode();
  LiveNode(const LiveNode&) = delete;
  LiveNode& operator=(const LiveNode&) = delete;

  void start();
  /// Stops the readers, then drains and stops the runtime (idempotent; safe from any thread
  /// except the node's own).
  void stop();

  /// After start(): how the IMU thread runs (FlightRuntime::imu_thread_setup()), and where the
  /// IMU reader feeding it runs.
  [[nodiscard]] std::string imu_thread_setup() const {
    return runtime_->imu_thread_setup() + reader_setup_;
  }
  /// Current status over the last diagnostics window (any thread).
  [[nodiscard]] NodeStatus status() const;
  /// Valid after stop().
  [[nodiscard]] runtime::RunReport run_report() const { return runtime_->report(); }
  [[nodiscard]] NodeReport node_report() const;

 private:
  struct Input;  // one subscribed topic: reader and counters
  void imu_loop();
  void lidar_loop();
  void diagnostics_loop();
  /// Takes the next status window (rates, latencies) – diagnostics thread.
  NodeStatus close_window();

  io::FrlioConfig config_;
  LiveNodeOptions options_;
  dds::Participant& participant_;
  std::unique_ptr<DdsOutputSink> sink_;
  std::unique_ptr<runtime::FlightRuntime> runtime_;
  std::unique_ptr<Input> imu_, lidar_;
  std::unique_ptr<dds::Publisher> diagnostics_;
  io::codec::PointTimePolicy time_policy_;

  std::atomic<bool> running_{false};
  bool stopped_ = false;
  std::mutex stop_mutex_;
  std::thread imu_thread_, lidar_thread_, diagnostics_thread_;
  std::string reader_setup_;  // after start(): where the IMU reader was pinned, if asked

  mutable std::mutex status_mutex_;  // the last closed window
  NodeStatus last_status_;
  uint64_t diagnostics_published_ = 0;  // diagnostics thread, read after join
  // Window bookkeeping (diagnostics thread).
  int64_t window_start_ns_ = 0;
  uint64_t window_imu_ = 0, window_lidar_ = 0, window_odom_ = 0;
};

/// "auto" | "config" | "custom" | "pointcloud2" → LidarMessage; nullopt otherwise.
[[nodiscard]] std::optional<LidarMessage> parse_lidar_message(const std::string& name);

}  // namespace frlio::node
