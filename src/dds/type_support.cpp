#include "dds/type_support.hpp"

#include <array>

#include "ros2_types.h"

namespace frlio::dds {
namespace {

// Top-level message types a topic can carry. Nested helpers (Header, Point, ...) are valid topic
// types in ROS 2 too, but nothing here publishes them.
constexpr std::array kTypes{
    TypeSupport{"sensor_msgs/msg/Imu", &sensor_msgs_msg_dds__Imu__desc},
    TypeSupport{"sensor_msgs/msg/PointCloud2", &sensor_msgs_msg_dds__PointCloud2__desc},
    TypeSupport{"livox_ros_driver2/msg/CustomMsg", &livox_ros_driver2_msg_dds__CustomMsg__desc},
    TypeSupport{"nav_msgs/msg/Odometry", &nav_msgs_msg_dds__Odometry__desc},
    TypeSupport{"nav_msgs/msg/Path", &nav_msgs_msg_dds__Path__desc},
    TypeSupport{"geometry_msgs/msg/PoseStamped", &geometry_msgs_msg_dds__PoseStamped__desc},
    TypeSupport{"tf2_msgs/msg/TFMessage", &tf2_msgs_msg_dds__TFMessage__desc},
    TypeSupport{"diagnostic_msgs/msg/DiagnosticArray",
                &diagnostic_msgs_msg_dds__DiagnosticArray__desc},
    TypeSupport{"px4_msgs/msg/VehicleOdometry", &px4_msgs_msg_dds__VehicleOdometry__desc},
};

}  // namespace

std::span<const TypeSupport> all_type_supports() {
  return kTypes;
}

const TypeSupport* find_type_support(std::string_view ros_type) {
  for (const TypeSupport& t : kTypes) {
    if (t.ros_type == ros_type) return &t;
  }
  return nullptr;
}

}  // namespace frlio::dds
