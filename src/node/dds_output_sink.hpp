// The runtime's outputs on DDS as a ROS 2 node publishes them: /odom (nav_msgs/Odometry at IMU
// rate, body twist, covariances, child_frame_id = body), /tf (odom → body), /path (10 Hz),
// /cloud_registered (one PointCloud2 per scan) and optionally PX4's
// /fmu/in/vehicle_visual_odometry. Each topic is written from one runtime thread only.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "dds/publisher.hpp"
#include "dds/px4_conversion.hpp"
#include "output/ros_messages.hpp"
#include "runtime/output_sink.hpp"

namespace frlio::node {

struct SinkOptions {
  output::FrameNames frames;
  std::string odom_topic = "/odom";
  std::string tf_topic = "/tf";
  std::string path_topic = "/path";
  std::string cloud_topic = "/cloud_registered";
  bool publish_tf = true;
  bool publish_path = true;
  bool publish_cloud = true;
  /// /cloud_registered in the gravity-aligned frame of /odom (flight.level_output).
  bool level_clouds = true;
  bool px4 = false;  ///< also px4_msgs/VehicleOdometry on px4_topic (best effort, as PX4 reads)
  std::string px4_topic = "/fmu/in/vehicle_visual_odometry";
  dds::Px4OdometryOptions px4_options;
};

/// Counters readable from any thread while the runtime runs.
struct OutputCounters {
  uint64_t odometry = 0;  ///< /odom samples written
  uint64_t px4 = 0;
  uint64_t paths = 0;
  uint64_t clouds = 0;
  uint64_t write_errors = 0;  ///< DDS writes that failed (any topic)
  bool has_output = false;
  flight::Health health = flight::Health::kInvalid;  ///< of the newest output
  int64_t last_t_ns = 0;
  double correction_age_s = 0;
  uint32_t reset_counter = 0;
};

class DdsOutputSink : public runtime::OutputSink {
 public:
  /// `observer` (optional) also gets every callback, after the DDS write (tests, recording).
  /// Throws dds::DdsError when a topic cannot be created.
  DdsOutputSink(dds::Participant& participant, const SinkOptions& options,
                runtime::OutputSink* observer = nullptr);

  void on_odometry(const flight::FlightOutput& out,
                   int64_t arrival_wall_ns) override;                  // IMU thread
  void on_path(const std::vector<runtime::PathPose>& poses) override;  // path thread
  void on_scan(const pipeline::ScanOutput& scan) override;             // mapping thread

  [[nodiscard]] OutputCounters counters() const;
  /// IMU received → /odom written latencies since the previous call (ns), for the diagnostics.
  /// (The whole run's distribution is the run report's IMU arrival → publish.)
  [[nodiscard]] std::vector<int64_t> take_latency_window();

 private:
  void count_write(const dds::PublishResult& r);

  SinkOptions options_;
  runtime::OutputSink* observer_;
  std::unique_ptr<dds::Publisher> odom_, tf_, path_, cloud_, px4_;
  std::vector<Eigen::Vector3f> levelled_;  // mapping thread only (on_scan)

  std::atomic<uint64_t> odometry_{0}, px4_count_{0}, paths_{0}, clouds_{0}, write_errors_{0};
  // One lock per output, held for a few stores; the diagnostics thread takes it once a second.
  mutable std::mutex latest_mutex_;
  OutputCounters latest_;           // newest output's health fields (a few scalars)
  std::vector<int64_t> window_ns_;  // latencies since the last take_latency_window()
};

/// CLOCK_REALTIME in ns (the clock ROS 2 stamps with; PX4's timestamp base through the agent).
[[nodiscard]] int64_t system_now_ns();

}  // namespace frlio::node
