// Types shared by every bag format (rosbag2 sqlite3, MCAP, ROS 1): topics, message views, issues.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace frlio::io {

/// A topic as a bag stores it.
struct TopicInfo {
  std::string name;                          ///< e.g. "/livox/imu"
  std::string type;                          ///< ROS 2 style "sensor_msgs/msg/Imu" (ROS 1: "sensor_msgs/Imu")
  std::string serialization_format = "cdr";  ///< "cdr" (ROS 2) or "ros1"
  std::string offered_qos_profiles;          ///< YAML list as rosbag2 writes it (may be empty)
  std::string type_description_hash;         ///< Jazzy RIHS01 hash (may be empty)
  uint64_t message_count = 0;
};

/// One message, zero-copy: `data` points into the reader's buffer and stays valid until the
/// next call to BagReader::next/seek. For "cdr" it includes the 4-byte encapsulation header.
struct BagMessageView {
  const TopicInfo* topic = nullptr;
  int64_t log_time_ns = 0;      ///< receive time (rosbag2 `timestamp`, MCAP log_time)
  int64_t publish_time_ns = 0;  ///< MCAP publish_time; equals log_time_ns where not stored
  std::span<const uint8_t> data;
};

/// A problem found while reading: reported, and reading goes on with what can still be read.
struct BagIssue {
  std::string file;
  uint64_t offset = 0;  ///< byte offset in `file` (0 when not meaningful)
  std::string topic;    ///< may be empty
  std::string problem;
};

/// Thrown at the API edge: unreadable file, unknown format, writer misuse.
class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class BagFormat { kSqlite3, kMcap, kRos1 };

enum class BagCompression { kNone, kZstd, kLz4 };

/// ROS 2 distribution a writer targets (sqlite3 schema v3 + metadata v5 for Humble,
/// schema v4 + metadata v9 for Jazzy).
enum class RosDistro { kHumble, kJazzy };

}  // namespace frlio::io
