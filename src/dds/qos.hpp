// QoS profiles as ROS 2 defines them (rmw/qos_profiles.h; interop.md §1). Deadline, lifespan and
// lease are infinite, liveliness automatic, autodispose off, data representation XCDR1.
#pragma once

#include <cstdint>
#include <string_view>

namespace frlio::dds {

enum class Reliability : uint8_t { kReliable, kBestEffort };
enum class Durability : uint8_t { kVolatile, kTransientLocal };

/// KEEP_LAST history of `depth` samples.
struct QosProfile {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int32_t depth = 10;
};

/// rmw_qos_profile_default: reliable, volatile, keep last 10 (our outputs; default inputs).
constexpr QosProfile ros_default_qos() {
  return {};
}
/// rmw_qos_profile_sensor_data: best effort, volatile, keep last 5 (sensor-data inputs).
constexpr QosProfile sensor_data_qos() {
  return {Reliability::kBestEffort, Durability::kVolatile, 5};
}
/// What PX4's uXRCE-DDS readers accept: best effort, volatile (keep last 10).
constexpr QosProfile px4_output_qos() {
  return {Reliability::kBestEffort, Durability::kVolatile, 10};
}

/// "reliable" / "best_effort".
std::string_view to_string(Reliability reliability);

}  // namespace frlio::dds
