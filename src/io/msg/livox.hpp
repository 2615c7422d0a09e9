// livox_ros_driver2/msg/CustomMsg and CustomPoint (same fields as ROS 1 livox_ros_driver).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "io/msg/time.hpp"

namespace frlio::io::msg {

/// livox_ros_driver2/msg/CustomPoint.
struct CustomPoint {
  uint32_t offset_time = 0;  ///< ns after CustomMsg::timebase
  float x = 0, y = 0, z = 0;  ///< m, LiDAR frame
  uint8_t reflectivity = 0;
  uint8_t tag = 0;   ///< bits 5-4: return index; low bits: noise confidence
  uint8_t line = 0;  ///< laser line (0..3 on the Mid-360)
  friend bool operator==(const CustomPoint&, const CustomPoint&) = default;
};

/// livox_ros_driver2/msg/CustomMsg. point_num should equal points.size(); decoders check it.
struct CustomMsg {
  Header header;
  uint64_t timebase = 0;  ///< ns, time of the first point
  uint32_t point_num = 0;
  uint8_t lidar_id = 0;
  std::array<uint8_t, 3> rsvd{};
  std::vector<CustomPoint> points;
  friend bool operator==(const CustomMsg&, const CustomMsg&) = default;
};

}  // namespace frlio::io::msg
