// Reading interface common to every bag format, and the factory that picks the format.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/bag/bag_types.hpp"

namespace frlio::io {

/// Iterates a bag's messages in log-time order (split bags merged). Not thread-safe.
class BagReader {
 public:
  virtual ~BagReader() = default;

  [[nodiscard]] virtual BagFormat format() const = 0;
  [[nodiscard]] virtual const std::vector<TopicInfo>& topics() const = 0;
  [[nodiscard]] virtual int64_t start_time_ns() const = 0;  ///< first log time (0 if empty)
  [[nodiscard]] virtual int64_t end_time_ns() const = 0;    ///< last log time (0 if empty)
  /// Full .msg definition text stored for a type (MCAP schema, Jazzy db3, ROS 1 connection);
  /// empty when the bag has none.
  [[nodiscard]] virtual std::string message_definition(const std::string& type) const = 0;

  /// Restrict iteration to these topics (empty = all). Resets to the start.
  virtual void set_topic_filter(const std::vector<std::string>& topics) = 0;
  /// Position so the next message is the first with log_time_ns >= t_ns.
  virtual void seek(int64_t t_ns) = 0;
  /// Next message in time order; false at the end (or when nothing more can be read).
  virtual bool next(BagMessageView& out) = 0;

  /// Problems met so far (corruption, truncation, bad lengths); reading continues past them.
  [[nodiscard]] virtual const std::vector<BagIssue>& issues() const = 0;
};

/// Opens a bag of any supported format: a rosbag2 directory (metadata.yaml optional), a single
/// `.db3` or `.mcap` file, or a ROS 1 `.bag` file. Throws BagError naming the path and the problem.
std::unique_ptr<BagReader> open_bag(const std::string& path);

}  // namespace frlio::io
