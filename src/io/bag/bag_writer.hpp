// Writing interface for rosbag2 bags (sqlite3 and MCAP storage), and its factory.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "io/bag/bag_types.hpp"

namespace frlio::io {

struct BagWriteOptions {
  BagFormat format = BagFormat::kMcap;  ///< kSqlite3 or kMcap (ROS 1 is read-only)
  RosDistro distro = RosDistro::kJazzy;
  BagCompression compression = BagCompression::kZstd;  ///< MCAP chunk compression
  uint64_t chunk_size_bytes = 4 * 1024 * 1024;         ///< MCAP; 0 = unchunked
};

/// Writes a rosbag2 bag directory (`<dir>/metadata.yaml` + `<dir>/<name>_0.{db3,mcap}`).
class BagWriter {
 public:
  virtual ~BagWriter() = default;
  /// Declares a topic. `message_definition` is the full concatenated .msg text (ros2msg);
  /// io/msg_definitions.hpp provides it for every fr-lio type.
  virtual void add_topic(const TopicInfo& topic, const std::string& message_definition) = 0;
  /// Appends one serialized message (CDR with encapsulation header) to a declared topic.
  virtual void write(const std::string& topic, int64_t log_time_ns, std::span<const uint8_t> data) = 0;
  /// Flushes, writes indexes/summary and metadata.yaml. Called by the destructor if needed.
  virtual void close() = 0;
};

/// Creates `dir` (must not exist or be empty) and returns a writer. Throws BagError.
std::unique_ptr<BagWriter> create_bag(const std::string& dir, const BagWriteOptions& options);

}  // namespace frlio::io
