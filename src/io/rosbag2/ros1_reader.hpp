// ROS 1 `.bag` (v2.0, raw/bz2/lz4 chunks) reader through Debian's librosbag-storage, with a
// linear-scan fallback (Ros1LinearReader) for bags whose index is missing or broken.
// Available when built with FRLIO_WITH_ROS1; otherwise open() throws BagError.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/issue_log.hpp"
#include "io/rosbag2/ros1_scan.hpp"

namespace frlio::io::rosbag2 {

struct Ros1OpenOptions {
  /// Read through the linear scanner even when librosbag could (tests compare the two paths).
  bool force_linear_scan = false;
  Ros1ScanLimits limits;
};

/// Messages come in receive-time order with serialization_format "ros1" and ROS 1 type names
/// ("sensor_msgs/Imu"); message_definition() is the connection header's definition text.
/// Every librosbag exception is caught here and turned into BagError (open) or BagIssue (read).
/// When librosbag refuses the bag (no index: a recording cut by power loss; or a damaged record
/// layout), the bag is read by the linear scanner instead and an issue says so.
class Ros1Reader final : public BagReader {
 public:
  static std::unique_ptr<Ros1Reader> open(const std::string& path,
                                          const Ros1OpenOptions& options = {});
  ~Ros1Reader() override;
  Ros1Reader(const Ros1Reader&) = delete;
  Ros1Reader& operator=(const Ros1Reader&) = delete;

  /// True when this build links librosbag-storage.
  static bool available();

  [[nodiscard]] BagFormat format() const override { return BagFormat::kRos1; }
  [[nodiscard]] const std::vector<TopicInfo>& topics() const override {
    return linear_ ? linear_->topics() : topics_;
  }
  [[nodiscard]] int64_t start_time_ns() const override {
    return linear_ ? linear_->start_time_ns() : start_ns_;
  }
  [[nodiscard]] int64_t end_time_ns() const override {
    return linear_ ? linear_->end_time_ns() : end_ns_;
  }
  [[nodiscard]] std::string message_definition(const std::string& type) const override;
  void set_topic_filter(const std::vector<std::string>& topics) override;
  void seek(int64_t t_ns) override;
  bool next(BagMessageView& out) override;
  [[nodiscard]] const std::vector<BagIssue>& issues() const override {
    return linear_ ? linear_->issues() : log_.issues();
  }
  /// True when this bag is read by the linear scanner rather than librosbag.
  [[nodiscard]] bool linear_scan() const { return linear_ != nullptr; }

 private:
  struct Impl;
  explicit Ros1Reader(std::string path);
  void rebuild_view();
  /// librosbag failed inside the bag (a damaged chunk): go on with the linear scanner right
  /// after the last message delivered, skipping what it cannot decode.
  bool continue_linearly(const std::string& why, BagMessageView& out);

  std::string path_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<BagReader> linear_;  ///< set when librosbag cannot read the bag
  std::vector<TopicInfo> topics_;
  std::vector<std::string> filter_;
  int64_t seek_ns_ = 0;
  Ros1ScanLimits limits_;
  bool delivered_any_ = false;  ///< since the last seek/filter
  int64_t last_time_ns_ = 0;    ///< of the last message delivered
  uint64_t delivered_at_last_time_ = 0;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  IssueLog log_;
};

}  // namespace frlio::io::rosbag2
