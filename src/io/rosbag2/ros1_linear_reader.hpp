// BagReader over a linear scan of a ROS 1 bag (ros1_scan.hpp): the fallback for bags librosbag
// refuses because their index is missing or broken (a recording cut by power loss).
#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/issue_log.hpp"
#include "io/rosbag2/ros1_scan.hpp"

namespace frlio::io::rosbag2 {

/// Same messages, order, topics, counts, seek and filter semantics as the librosbag path on an
/// intact bag: per connection the messages sorted by time (stable, like librosbag's index
/// multiset), merged across connections exactly as rosbag::View does (ties included), and
/// librosbag's TIME_MIN start (a message stamped 0 s 0 ns is not visible through either path).
class Ros1LinearReader final : public BagReader {
 public:
  /// Maps `path` read-only for the reader's lifetime. `prior_issues` come first in issues().
  /// Throws BagError naming the file when no message at all can be read.
  static std::unique_ptr<Ros1LinearReader> open(const std::string& path,
                                                const Ros1ScanLimits& limits = {},
                                                std::vector<BagIssue> prior_issues = {});
  /// Over bytes owned by the caller (must outlive the reader); `name` is the file in issues.
  static std::unique_ptr<Ros1LinearReader> over_bytes(const std::string& name,
                                                      std::span<const uint8_t> bytes,
                                                      const Ros1ScanLimits& limits = {},
                                                      std::vector<BagIssue> prior_issues = {});
  ~Ros1LinearReader() override;
  Ros1LinearReader(const Ros1LinearReader&) = delete;
  Ros1LinearReader& operator=(const Ros1LinearReader&) = delete;

  [[nodiscard]] BagFormat format() const override { return BagFormat::kRos1; }
  [[nodiscard]] const std::vector<TopicInfo>& topics() const override { return topics_; }
  [[nodiscard]] int64_t start_time_ns() const override { return start_ns_; }
  [[nodiscard]] int64_t end_time_ns() const override { return end_ns_; }
  [[nodiscard]] std::string message_definition(const std::string& type) const override;
  void set_topic_filter(const std::vector<std::string>& topics) override;
  void seek(int64_t t_ns) override;
  bool next(BagMessageView& out) override;
  /// seek(t_ns), then pass over the first `already_delivered` messages stamped exactly t_ns
  /// (another reader delivered them) without reading them.
  void seek_past(int64_t t_ns, uint64_t already_delivered);
  [[nodiscard]] const std::vector<BagIssue>& issues() const override { return log_.issues(); }

 private:
  /// Messages of one connection from the start time on (rosbag::MessageRange).
  struct Range {
    const std::vector<Ros1MessageEntry>* entries = nullptr;
    size_t topic = 0;
  };
  /// rosbag::ViewIterHelper: a position inside one range.
  struct Cursor {
    size_t range = 0;
    size_t pos = 0;
  };
  struct CachedChunk {
    uint32_t chunk = 0;
    uint64_t last_use = 0;
    std::vector<uint8_t> bytes;
  };

  Ros1LinearReader(std::string name, std::span<const uint8_t> bytes, void* mapping,
                   size_t mapping_bytes);
  void load(const Ros1ScanLimits& limits, std::vector<BagIssue> prior_issues);
  void rebuild_view();
  void sort_cursors();
  /// The decompressed chunk, from the cache when possible; empty span + issue on failure.
  std::span<const uint8_t> chunk_bytes(uint32_t chunk);

  std::string name_;
  std::span<const uint8_t> bytes_;
  void* mapping_ = nullptr;
  size_t mapping_bytes_ = 0;
  Ros1Scan scan_;
  std::map<uint32_t, size_t> topic_of_connection_;
  std::map<std::string, std::string> definitions_;  ///< by ROS 1 type
  std::vector<TopicInfo> topics_;
  std::vector<std::string> filter_;
  int64_t seek_ns_ = 0;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  std::vector<Range> ranges_;
  std::vector<Cursor> cursors_;
  std::vector<CachedChunk> cache_;
  uint64_t use_clock_ = 0;
  bool failed_ = false;
  IssueLog log_;
};

}  // namespace frlio::io::rosbag2
