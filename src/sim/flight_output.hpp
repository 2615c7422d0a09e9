// Writing a simulated flight to disk: one rosbag2 (MCAP or sqlite3) with /livox/lidar, /livox/imu
// and /mocap/pose, ground-truth files and a FAST-LIO-style sensor config.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "core/sensor_types.hpp"
#include "io/bag/bag_types.hpp"
#include "io/msg/geometry.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/point_cloud2.hpp"
#include "sim/flight.hpp"

namespace frlio::sim {

struct FlightOutputOptions {
  std::string out_dir;  ///< bag directory (must not exist or be empty); extra files go inside
  io::BagFormat format = io::BagFormat::kMcap;
  io::RosDistro distro = io::RosDistro::kJazzy;
  bool lidar_as_point_cloud2 = false;  ///< /livox/lidar as sensor_msgs/PointCloud2 (driver layout)
  double ground_truth_rate_hz = 200.0;
  std::function<void(double)> progress;  ///< 0..1, about every simulated second
};

struct FlightOutputSummary {
  std::string bag_dir;
  uint64_t imu_messages = 0, lidar_messages = 0, mocap_messages = 0, lidar_points = 0;
  uint64_t ground_truth_rows = 0;
};

/// Simulates `config` and writes it. Throws io::BagError / io::FileError / std::invalid_argument.
FlightOutputSummary write_flight(const FlightConfig& config, const FlightOutputOptions& options);

/// Livox frame name used by the driver for both LiDAR and IMU messages.
inline constexpr const char* kLivoxFrame = "livox_frame";

/// livox_ros_driver2/CustomMsg: header.stamp = timebase = packet stamp, offset_time = t − timebase.
io::msg::CustomMsg to_custom_msg(const core::LidarPacket& packet);
/// sensor_msgs/PointCloud2 in the Livox driver layout: x y z intensity (float32 at 0/4/8/12),
/// tag (uint8 at 16), line (uint8 at 17), timestamp (float64 absolute ns at 18); point_step 26.
io::msg::PointCloud2 to_livox_point_cloud2(const core::LidarPacket& packet);
/// sensor_msgs/Imu as the Livox driver fills it (orientation and covariances left at zero).
io::msg::Imu to_imu_msg(const core::ImuSample& sample);
/// geometry_msgs/PoseStamped of the mocap rigid body in frame "mocap" (= the sim world frame).
io::msg::PoseStamped to_pose_msg(const MocapSample& sample);
/// FAST-LIO-style sensor description (common/preprocess/mapping/init keys).
std::string sensor_config_yaml(const FlightConfig& config, bool lidar_as_point_cloud2);
/// Everything about the simulation (scene, trajectory, seed, models, faults, frames).
std::string sim_info_yaml(const FlightConfig& config);

}  // namespace frlio::sim
