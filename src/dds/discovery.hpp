// Topics other participants publish, from the DCPSPublication built-in topic (what
// `ros2 topic list -t` shows: only "rt/" topics, named and typed the ROS 2 way).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dds/participant.hpp"

namespace frlio::dds {

struct DiscoveredTopic {
  std::string ros_topic;   ///< "/odom"
  std::string ros_type;    ///< "nav_msgs/msg/Odometry" ("" if the DDS type is not ROS-shaped)
  std::string dds_type;    ///< "nav_msgs::msg::dds_::Odometry_"
  int32_t publishers = 0;  ///< alive writers seen
  bool reliable = true;    ///< false if any writer is best-effort
};

/// Watches remote publications. poll() reads the built-in topic; call it repeatedly while
/// discovery runs (first matches take ~10 ms with Cyclone peers, ~1 s with Fast DDS).
class TopicDiscovery {
 public:
  explicit TopicDiscovery(Participant& participant, bool include_own = false);
  ~TopicDiscovery();
  TopicDiscovery(const TopicDiscovery&) = delete;
  TopicDiscovery& operator=(const TopicDiscovery&) = delete;

  /// Re-reads alive publications; returns the "rt/" topics sorted by name (then type).
  std::vector<DiscoveredTopic> poll();

 private:
  int32_t participant_ = 0;
  int32_t reader_ = 0;
  bool include_own_ = false;
};

}  // namespace frlio::dds
