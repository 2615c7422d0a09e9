// geometry_msgs types used by fr-lio, as plain structs with the ROS 2 field lists.
#pragma once

#include <array>
#include <vector>

#include "io/msg/time.hpp"

namespace frlio::io::msg {

/// geometry_msgs/msg/Point (m).
struct Point {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Point&, const Point&) = default;
};
/// geometry_msgs/msg/Vector3.
struct Vector3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vector3&, const Vector3&) = default;
};
/// geometry_msgs/msg/Quaternion (identity by default, as in ROS 2).
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
  friend bool operator==(const Quaternion&, const Quaternion&) = default;
};
/// geometry_msgs/msg/Pose.
struct Pose {
  Point position;
  Quaternion orientation;
  friend bool operator==(const Pose&, const Pose&) = default;
};
/// geometry_msgs/msg/PoseWithCovariance: covariance row-major over (x, y, z, rotX, rotY, rotZ).
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};
  friend bool operator==(const PoseWithCovariance&, const PoseWithCovariance&) = default;
};
/// geometry_msgs/msg/Twist.
struct Twist {
  Vector3 linear;
  Vector3 angular;
  friend bool operator==(const Twist&, const Twist&) = default;
};
/// geometry_msgs/msg/TwistWithCovariance.
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
  friend bool operator==(const TwistWithCovariance&, const TwistWithCovariance&) = default;
};
/// geometry_msgs/msg/PoseStamped.
struct PoseStamped {
  Header header;
  Pose pose;
  friend bool operator==(const PoseStamped&, const PoseStamped&) = default;
};
/// geometry_msgs/msg/Transform.
struct Transform {
  Vector3 translation;
  Quaternion rotation;
  friend bool operator==(const Transform&, const Transform&) = default;
};
/// geometry_msgs/msg/TransformStamped.
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Transform transform;
  friend bool operator==(const TransformStamped&, const TransformStamped&) = default;
};

}  // namespace frlio::io::msg
