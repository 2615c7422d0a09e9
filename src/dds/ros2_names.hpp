// ROS 2 <-> DDS naming (interop.md §1): topics "/odom" <-> "rt/odom", types
// "nav_msgs/msg/Odometry" <-> "nav_msgs::msg::dds_::Odometry_".
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace frlio::dds {

/// Thrown at the API edge for caller bugs and setup failures (unknown type, bad topic name, a
/// domain that cannot be created). Data conditions are reported through result structs.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "/odom" or "odom" -> "rt/odom". nullopt for an empty name, "//", a trailing '/' or characters
/// ROS 2 does not allow in topic names.
std::optional<std::string> ros_topic_to_dds(std::string_view ros_topic);

/// "rt/odom" -> "/odom"; nullopt if the DDS topic is not a ROS 2 topic (no "rt/" prefix).
std::optional<std::string> dds_topic_to_ros(std::string_view dds_topic);

/// "nav_msgs/msg/Odometry" -> "nav_msgs::msg::dds_::Odometry_"; nullopt if not "pkg/msg/Name".
std::optional<std::string> ros_type_to_dds(std::string_view ros_type);

/// "nav_msgs::msg::dds_::Odometry_" -> "nav_msgs/msg/Odometry"; nullopt if not that shape.
std::optional<std::string> dds_type_to_ros(std::string_view dds_type);

/// ROS 2 types frlio::dds can publish and subscribe ("pkg/msg/Name"), sorted.
std::vector<std::string> supported_ros_types();

/// True if `ros_type` is in supported_ros_types().
bool is_supported_ros_type(std::string_view ros_type);

}  // namespace frlio::dds
