// K-way merge of several BagReaders (the files of a split bag) into one time-ordered stream.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/issue_log.hpp"

namespace frlio::io::rosbag2 {

/// Merges per-file readers by log time (ties: file order, then each file's own order). Topics
/// are united by name with summed counts. Views stay zero-copy: the child that produced the
/// last message is advanced only on the following next().
class MergeReader final : public BagReader {
 public:
  /// `parts` must be non-empty. `files` names each part (for info); `issues` are problems met
  /// before reading (metadata.yaml, missing files), reported first.
  MergeReader(std::vector<std::unique_ptr<BagReader>> parts, std::vector<std::string> files,
              std::vector<BagIssue> issues);

  [[nodiscard]] BagFormat format() const override { return parts_.front().reader->format(); }
  [[nodiscard]] const std::vector<TopicInfo>& topics() const override { return topics_; }
  [[nodiscard]] int64_t start_time_ns() const override { return start_ns_; }
  [[nodiscard]] int64_t end_time_ns() const override { return end_ns_; }
  [[nodiscard]] std::string message_definition(const std::string& type) const override;
  void set_topic_filter(const std::vector<std::string>& topics) override;
  void seek(int64_t t_ns) override;
  bool next(BagMessageView& out) override;
  [[nodiscard]] const std::vector<BagIssue>& issues() const override;

  /// Appends problems found after construction (e.g. metadata vs storage counts).
  void add_issues(std::vector<BagIssue> issues) {
    for (BagIssue& issue : issues) own_.add(std::move(issue));
  }
  /// The storage files merged, in the order given.
  [[nodiscard]] const std::vector<std::string>& files() const { return files_; }

 private:
  struct Part {
    std::unique_ptr<BagReader> reader;
    BagMessageView current;
    bool has_current = false;
    int64_t last_time_ns = INT64_MIN;
    std::vector<size_t> topic_map;  ///< child topic index -> merged topic index
  };
  void advance(size_t index);
  void prime();

  std::vector<Part> parts_;
  std::vector<std::string> files_;
  std::vector<TopicInfo> topics_;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  size_t pending_advance_ = SIZE_MAX;  ///< part whose message was handed out last
  IssueLog own_;
  mutable std::vector<BagIssue> all_issues_;
};

}  // namespace frlio::io::rosbag2
