// nav_msgs/msg/Odometry, nav_msgs/msg/Path and tf2_msgs/msg/TFMessage as plain structs.
#pragma once

#include <string>
#include <vector>

#include "io/msg/geometry.hpp"

namespace frlio::io::msg {

/// nav_msgs/msg/Odometry: pose in header.frame_id, twist in child_frame_id (body frame).
struct Odometry {
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
  friend bool operator==(const Odometry&, const Odometry&) = default;
};

/// nav_msgs/msg/Path.
struct Path {
  Header header;
  std::vector<PoseStamped> poses;
  friend bool operator==(const Path&, const Path&) = default;
};

/// tf2_msgs/msg/TFMessage.
struct TFMessage {
  std::vector<TransformStamped> transforms;
  friend bool operator==(const TFMessage&, const TFMessage&) = default;
};

}  // namespace frlio::io::msg
