// sensor_msgs/msg/Imu as a plain struct.
#pragma once

#include <array>

#include "io/msg/geometry.hpp"

namespace frlio::io::msg {

/// sensor_msgs/msg/Imu. covariance[0] = -1 marks a quantity as absent (ROS convention).
/// Note: the Livox driver publishes linear_acceleration in g, not m/s² (normalised in core).
struct Imu {
  Header header;
  Quaternion orientation;
  std::array<double, 9> orientation_covariance{};
  Vector3 angular_velocity;  ///< rad/s
  std::array<double, 9> angular_velocity_covariance{};
  Vector3 linear_acceleration;  ///< m/s² by ROS convention (g from the Livox driver)
  std::array<double, 9> linear_acceleration_covariance{};
  friend bool operator==(const Imu&, const Imu&) = default;
};

}  // namespace frlio::io::msg
