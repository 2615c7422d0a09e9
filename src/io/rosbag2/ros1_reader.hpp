// ROS 1 `.bag` (v2.0, raw/bz2/lz4 chunks) reader through Debian's librosbag-storage.
// Available when built with FRLIO_WITH_ROS1; otherwise open() throws BagError.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/issue_log.hpp"

namespace frlio::io::rosbag2 {

/// Messages come in receive-time order with serialization_format "ros1" and ROS 1 type names
/// ("sensor_msgs/Imu"); message_definition() is the connection header's definition text.
/// Every librosbag exception is caught here and turned into BagError (open) or BagIssue (read).
class Ros1Reader final : public BagReader {
 public:
  static std::unique_ptr<Ros1Reader> open(const std::string& path);
  ~Ros1Reader() override;
  Ros1Reader(const Ros1Reader&) = delete;
  Ros1Reader& operator=(const Ros1Reader&) = delete;

  /// True when this build links librosbag-storage.
  static bool available();

  [[nodiscard]] BagFormat format() const override { return BagFormat::kRos1; }
  [[nodiscard]] const std::vector<TopicInfo>& topics() const override { return topics_; }
  [[nodiscard]] int64_t start_time_ns() const override { return start_ns_; }
  [[nodiscard]] int64_t end_time_ns() const override { return end_ns_; }
  [[nodiscard]] std::string message_definition(const std::string& type) const override;
  void set_topic_filter(const std::vector<std::string>& topics) override;
  void seek(int64_t t_ns) override;
  bool next(BagMessageView& out) override;
  [[nodiscard]] const std::vector<BagIssue>& issues() const override { return log_.issues(); }

 private:
  struct Impl;
  explicit Ros1Reader(std::string path);
  void rebuild_view();

  std::string path_;
  std::unique_ptr<Impl> impl_;
  std::vector<TopicInfo> topics_;
  std::vector<std::string> filter_;
  int64_t seek_ns_ = 0;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  IssueLog log_;
};

}  // namespace frlio::io::rosbag2
