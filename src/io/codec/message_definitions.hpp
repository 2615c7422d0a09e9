// .msg definitions of the supported types, the MCAP/rosbag2 `ros2msg` schema text, and ROS 1 <->
// ROS 2 type-name mapping.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace frlio::io::codec {

/// The ROS 2 .msg text of `ros2_type` ("sensor_msgs/msg/Imu" or "sensor_msgs/Imu"), or nullopt.
std::optional<std::string_view> message_definition(std::string_view ros2_type);

/// The `ros2msg` schema text MCAP and rosbag2 (Jazzy message_definitions) store: the root .msg
/// text, then for every dependency (depth-first, sorted, deduplicated)
/// "\n" + 80 '=' + "\nMSG: pkg/Name\n" + its text. nullopt if the type or a dependency is unknown.
std::optional<std::string> ros2msg_schema(std::string_view ros2_type);

/// Complex field types `ros2_type` refers to directly, as "pkg/msg/Name", sorted, unique
/// (resolving unqualified names to the same package and `Header` to std_msgs).
std::vector<std::string> direct_dependencies(std::string_view ros2_type);

/// Every type with a definition here ("pkg/msg/Name"), sorted.
std::vector<std::string> known_ros2_types();

/// "sensor_msgs/Imu" -> "sensor_msgs/msg/Imu"; "livox_ros_driver/CustomMsg" ->
/// "livox_ros_driver2/msg/CustomMsg"; "tf/tfMessage" -> "tf2_msgs/msg/TFMessage". Names already in
/// ROS 2 form pass through. nullopt if `ros1_type` is not "pkg/Name".
std::optional<std::string> ros1_to_ros2_type(std::string_view ros1_type);

/// "sensor_msgs/msg/Imu" -> "sensor_msgs/Imu" (livox_ros_driver2 keeps its package name).
/// nullopt if `ros2_type` is not "pkg/msg/Name" or "pkg/Name".
std::optional<std::string> ros2_to_ros1_type(std::string_view ros2_type);

}  // namespace frlio::io::codec
