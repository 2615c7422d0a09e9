// sensor_msgs/msg/PointField and sensor_msgs/msg/PointCloud2 as plain structs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/msg/time.hpp"

namespace frlio::io::msg {

/// sensor_msgs/msg/PointField.
struct PointField {
  static constexpr uint8_t kInt8 = 1;
  static constexpr uint8_t kUint8 = 2;
  static constexpr uint8_t kInt16 = 3;
  static constexpr uint8_t kUint16 = 4;
  static constexpr uint8_t kInt32 = 5;
  static constexpr uint8_t kUint32 = 6;
  static constexpr uint8_t kFloat32 = 7;
  static constexpr uint8_t kFloat64 = 8;

  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
  friend bool operator==(const PointField&, const PointField&) = default;
};

/// sensor_msgs/msg/PointCloud2. Typed per-point access lives in io/point_cloud2_access.hpp.
struct PointCloud2 {
  Header header;
  uint32_t height = 0;
  uint32_t width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0;
  uint32_t row_step = 0;
  std::vector<uint8_t> data;
  bool is_dense = false;
  friend bool operator==(const PointCloud2&, const PointCloud2&) = default;
};

}  // namespace frlio::io::msg
