// Flight-layer outputs as ROS 2 messages: nav_msgs/Odometry, nav_msgs/Path, tf2_msgs/TFMessage,
// sensor_msgs/PointCloud2 of a registered scan. Shared by the bag writer and the DDS publisher.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flight/flight_output.hpp"
#include "io/msg/odometry.hpp"
#include "io/msg/point_cloud2.hpp"
#include "runtime/path_builder.hpp"

namespace frlio::output {

/// Frame names of the published messages.
struct FrameNames {
  std::string odom = "odom";      ///< header.frame_id (world)
  std::string body = "imu_link";  ///< child_frame_id (the IMU origin)
};

/// Pose (filtered), body twist (filtered), both covariances row-major in ROS order.
[[nodiscard]] io::msg::Odometry to_odometry(const flight::FlightOutput& out,
                                            const FrameNames& frames);
/// odom → body transform of the same output.
[[nodiscard]] io::msg::TFMessage to_tf(const flight::FlightOutput& out, const FrameNames& frames);
[[nodiscard]] io::msg::Path to_path(std::span<const runtime::PathPose> poses,
                                    const FrameNames& frames);
/// World-frame registered points as an x, y, z (float32) cloud stamped t_ns.
[[nodiscard]] io::msg::PointCloud2 to_cloud(std::span<const Eigen::Vector3f> points_w, int64_t t_ns,
                                            const FrameNames& frames);

}  // namespace frlio::output
