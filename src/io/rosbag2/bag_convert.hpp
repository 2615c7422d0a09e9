// Converts any readable bag (rosbag2 sqlite3/MCAP directory or file, ROS 1 .bag) into a rosbag2
// bag directory; ROS 1 messages of supported types are transcoded to CDR with ROS 2 type names.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"

namespace frlio::io::rosbag2 {

struct ConvertOptions {
  BagWriteOptions write;            ///< output storage, distro, MCAP compression
  std::vector<std::string> topics;  ///< topics to copy (empty = all)
};

struct ConvertReport {
  uint64_t messages_read = 0;
  uint64_t messages_written = 0;
  /// Topics left out because their ROS 1 type has no transcoder: "topic (type)" -> messages.
  std::map<std::string, uint64_t> skipped_unsupported;
  /// ROS 1 messages that failed to decode, per topic (they are dropped).
  std::map<std::string, uint64_t> transcode_failures;
  /// Messages kept although the codec found them inconsistent (e.g. CustomMsg point_num).
  uint64_t inconsistent_kept = 0;
  std::vector<std::string> warnings;        ///< bounded; first failures with their reasons
  std::vector<BagIssue> input_issues;       ///< the reader's issues at the end
  std::vector<std::string> missing_topics;  ///< requested topics the input does not have
};

/// Reads `in` (anything open_bag accepts) and writes the bag directory `out` (create_bag).
/// Throws BagError when `in` cannot be opened or `out` cannot be created.
ConvertReport convert_bag(const std::string& in, const std::string& out,
                          const ConvertOptions& options);

}  // namespace frlio::io::rosbag2
