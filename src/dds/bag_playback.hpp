// Publishes a bag's topics on DDS at their recorded timing, like `ros2 bag play`: rosbag2/MCAP CDR
// payloads go out unchanged; ROS 1 messages of supported types are transcoded to CDR first.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "io/bag/bag_reader.hpp"

namespace frlio::dds {

struct PlayOptions {
  double rate = 1.0;                ///< speed factor (> 0); 2 = twice as fast
  bool loop = false;                ///< start over at the end (until keep_going says stop)
  std::vector<std::string> topics;  ///< only these (empty = every supported topic)
  /// Before the first message, wait up to this long for a subscriber on any played topic (volatile
  /// samples sent before a match are lost), then up to match_grace more (within the same limit)
  /// for the other played topics: a node's readers are discovered one after another, and its
  /// LiDAR reader matching 10 ms after its IMU reader would lose the first packet. 0 = do not wait.
  std::chrono::milliseconds wait_for_subscribers{1000};
  std::chrono::milliseconds match_grace{500};
  QosProfile qos = ros_default_qos();
};

struct PlayTopicStats {
  std::string topic;
  std::string bag_type;  ///< as stored in the bag
  std::string ros_type;  ///< published type ("" when skipped)
  uint64_t published = 0;
  uint64_t rejected = 0;  ///< payloads that are not valid CDR / could not be transcoded
  std::string skipped;    ///< why the topic is not played ("" = played)
  std::string last_error;
};

struct PlayReport {
  std::vector<PlayTopicStats> topics;
  uint64_t published = 0;
  int loops_done = 0;
  double wall_s = 0;
  double max_lateness_ms = 0;  ///< worst delay behind the recorded schedule
  std::string match_warning;   ///< e.g. "no subscriber matched /odom within 1 s"
};

/// Plays `bag` on `participant`. `keep_going` (optional) is polled between messages; returning
/// false stops playback. Throws DdsError only for setup failures (e.g. a topic name DDS rejects).
PlayReport play_bag(Participant& participant, io::BagReader& bag, const PlayOptions& options,
                    const std::function<bool()>& keep_going = nullptr);

}  // namespace frlio::dds
