// diagnostic_msgs/msg/{KeyValue, DiagnosticStatus, DiagnosticArray} as plain structs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/msg/time.hpp"

namespace frlio::io::msg {

/// diagnostic_msgs/msg/KeyValue.
struct KeyValue {
  std::string key;
  std::string value;
  friend bool operator==(const KeyValue&, const KeyValue&) = default;
};

/// diagnostic_msgs/msg/DiagnosticStatus. `level` is a ROS `byte` (one octet on the wire).
struct DiagnosticStatus {
  static constexpr uint8_t kOk = 0;
  static constexpr uint8_t kWarn = 1;
  static constexpr uint8_t kError = 2;
  static constexpr uint8_t kStale = 3;

  uint8_t level = kOk;
  std::string name;         ///< "component: test"
  std::string message;      ///< human-readable summary
  std::string hardware_id;  ///< unique hardware identifier
  std::vector<KeyValue> values;
  friend bool operator==(const DiagnosticStatus&, const DiagnosticStatus&) = default;
};

/// diagnostic_msgs/msg/DiagnosticArray.
struct DiagnosticArray {
  Header header;
  std::vector<DiagnosticStatus> status;
  friend bool operator==(const DiagnosticArray&, const DiagnosticArray&) = default;
};

}  // namespace frlio::io::msg
