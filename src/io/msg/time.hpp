// builtin_interfaces/msg/Time and std_msgs/msg/Header as plain structs (ROS 2 field lists).
#pragma once

#include <cstdint>
#include <string>

namespace frlio::io::msg {

/// builtin_interfaces/msg/Time: seconds and nanoseconds since the epoch.
struct Time {
  int32_t sec = 0;
  uint32_t nanosec = 0;

  /// Nanoseconds since the epoch (interfaces use integer ns everywhere).
  [[nodiscard]] int64_t to_ns() const { return int64_t{sec} * 1'000'000'000 + nanosec; }
  /// Splits t_ns into sec/nanosec with nanosec in [0, 1e9), also for negative times.
  static Time from_ns(int64_t t_ns) {
    int64_t sec = t_ns / 1'000'000'000;
    int64_t nsec = t_ns % 1'000'000'000;
    if (nsec < 0) {
      nsec += 1'000'000'000;
      sec -= 1;
    }
    return Time{static_cast<int32_t>(sec), static_cast<uint32_t>(nsec)};
  }
  friend bool operator==(const Time&, const Time&) = default;
};

/// std_msgs/msg/Header (ROS 2 has no `seq`; the ROS 1 codec handles it at the edge).
struct Header {
  Time stamp;
  std::string frame_id;
  friend bool operator==(const Header&, const Header&) = default;
};

}  // namespace frlio::io::msg
