// Internal: the idlc descriptor of every supported ROS 2 type. Include only from frlio_dds .cpp
// files (pulls in the Cyclone C headers).
#pragma once

#include <span>
#include <string_view>

#include <dds/dds.h>

namespace frlio::dds {

struct TypeSupport {
  std::string_view ros_type;                 ///< "nav_msgs/msg/Odometry"
  const dds_topic_descriptor_t* descriptor;  ///< m_typename "nav_msgs::msg::dds_::Odometry_"
};

/// Every supported top-level message type.
std::span<const TypeSupport> all_type_supports();

/// The entry for `ros_type` ("pkg/msg/Name"), or nullptr.
const TypeSupport* find_type_support(std::string_view ros_type);

}  // namespace frlio::dds
