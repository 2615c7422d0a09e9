// BagSource: topic type detection, CDR / ROS 1 decoding and conversion to core sensor types.
#include "pipeline/bag_source.hpp"

#include <algorithm>
#include <stdexcept>

#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/codec/ros1.hpp"
#include "io/codec/sensor_conversions.hpp"

namespace frlio::pipeline {
namespace {

constexpr size_t kMaxIssues = 200;

std::string ros2_name(const io::TopicInfo& t) {
  if (t.serialization_format == "ros1") {
    if (auto n = io::codec::ros1_to_ros2_type(t.type)) return *n;
  }
  return t.type;
}

template <class Msg>
io::codec::DecodeResult decode(bool ros1, std::span<const uint8_t> bytes, Msg& out) {
  return ros1 ? io::codec::decode_ros1(bytes, out) : io::codec::decode_cdr(bytes, out);
}

}  // namespace

io::codec::PointTimePolicy point_time_policy(const core::PreprocessParams& preprocess) {
  io::codec::PointTimePolicy p;
  if (preprocess.lidar_type == core::LidarType::kVelodyne ||
      preprocess.lidar_type == core::LidarType::kOuster) {
    p.mode = io::codec::PointTimePolicy::Mode::kRelativeUnit;
    p.unit = static_cast<io::codec::TimeUnit>(static_cast<int>(preprocess.timestamp_unit));
  }
  return p;
}

BagSource::BagSource(const std::string& path, const std::string& lidar_topic,
                     const std::string& imu_topic, io::codec::PointTimePolicy time_policy)
    : reader_(io::open_bag(path)),
      lidar_topic_(lidar_topic),
      imu_topic_(imu_topic),
      time_policy_(std::move(time_policy)) {
  const io::TopicInfo* lidar = nullptr;
  const io::TopicInfo* imu = nullptr;
  std::string present;
  for (const io::TopicInfo& t : reader_->topics()) {
    present += (present.empty() ? "" : ", ") + t.name + " [" + t.type + "]";
    if (t.name == lidar_topic) lidar = &t;
    if (t.name == imu_topic) imu = &t;
  }
  if (present.empty()) present = "none";
  if (lidar == nullptr) {
    throw std::runtime_error(path + ": LiDAR topic '" + lidar_topic +
                             "' (common.lid_topic) not in the bag; topics: " + present);
  }
  if (imu == nullptr) {
    throw std::runtime_error(path + ": IMU topic '" + imu_topic +
                             "' (common.imu_topic) not in the bag; topics: " + present);
  }
  if (lidar->serialization_format != imu->serialization_format) {
    throw std::runtime_error(path + ": LiDAR and IMU topics use different serializations");
  }
  ros1_ = lidar->serialization_format == "ros1";
  if (!ros1_ && lidar->serialization_format != "cdr") {
    throw std::runtime_error(path + ": unsupported serialization '" + lidar->serialization_format +
                             "'");
  }
  lidar_type_name_ = ros2_name(*lidar);
  if (lidar_type_name_ == "livox_ros_driver2/msg/CustomMsg" ||
      lidar_type_name_ == "livox_ros_driver/msg/CustomMsg") {
    lidar_type_ = LidarMessageType::kLivoxCustomMsg;
  } else if (lidar_type_name_ == "sensor_msgs/msg/PointCloud2") {
    lidar_type_ = LidarMessageType::kPointCloud2;
  } else {
    throw std::runtime_error(
        path + ": LiDAR topic '" + lidar_topic + "' has type " + lidar->type +
        "; expected livox_ros_driver2/msg/CustomMsg or sensor_msgs/msg/PointCloud2");
  }
  if (ros2_name(*imu) != "sensor_msgs/msg/Imu") {
    throw std::runtime_error(path + ": IMU topic '" + imu_topic + "' has type " + imu->type +
                             "; expected sensor_msgs/msg/Imu");
  }
  imu_message_count_ = imu->message_count;
  reader_->set_topic_filter({lidar_topic, imu_topic});
  last_log_ns_ = reader_->start_time_ns();
}

BagSource::~BagSource() = default;

bool BagSource::next(SourceMessage& out) {
  io::BagMessageView view;
  while (reader_->next(view)) {
    last_log_ns_ = view.log_time_ns;
    out.log_time_ns = view.log_time_ns;
    io::codec::DecodeResult status;
    const bool is_imu = view.topic != nullptr && view.topic->name == imu_topic_;
    if (is_imu) {
      status = decode(ros1_, view.data, imu_msg_);
      if (status.ok() || status.error == io::codec::DecodeError::kInconsistent) {
        if (!status.ok()) ++stats_.inconsistent_messages;
        out.kind = SourceMessage::Kind::kImu;
        out.imu = io::codec::to_imu_sample(imu_msg_);
        ++stats_.imu_messages;
        return true;
      }
    } else {
      // Converted straight into out.lidar: its point buffer is reused from the last message.
      io::codec::LidarConversionReport report;
      if (lidar_type_ == LidarMessageType::kLivoxCustomMsg) {
        status = decode(ros1_, view.data, custom_msg_);
        if (status.ok() || status.error == io::codec::DecodeError::kInconsistent) {
          report = io::codec::to_lidar_packet(custom_msg_, out.lidar);
        }
      } else {
        status = decode(ros1_, view.data, cloud_msg_);
        if (status.ok() || status.error == io::codec::DecodeError::kInconsistent) {
          io::codec::LidarPacketResult converted =
              io::codec::to_lidar_packet(cloud_msg_, time_policy_);
          report = std::move(converted.report);
          out.lidar = std::move(converted.packet);
        }
      }
      if (status.ok() || status.error == io::codec::DecodeError::kInconsistent) {
        if (!status.ok()) ++stats_.inconsistent_messages;
        if (report.status.ok()) {
          stats_.dropped_points +=
              static_cast<int64_t>(report.dropped_nonfinite + report.dropped_bad_time);
          out.kind = SourceMessage::Kind::kLidar;
          ++stats_.lidar_messages;
          return true;
        }
        status = report.status;
      }
    }
    ++stats_.decode_failures;
    if (issues_.size() < kMaxIssues) {
      issues_.push_back((view.topic ? view.topic->name : std::string("?")) + " @ " +
                        std::to_string(view.log_time_ns) + " ns: " + status.message());
    }
  }
  return false;
}

double BagSource::progress() const {
  const int64_t span = reader_->end_time_ns() - reader_->start_time_ns();
  if (span <= 0) return 1.0;
  const double f =
      static_cast<double>(last_log_ns_ - reader_->start_time_ns()) / static_cast<double>(span);
  return std::clamp(f, 0.0, 1.0);
}

int64_t BagSource::duration_ns() const {
  return reader_->end_time_ns() - reader_->start_time_ns();
}

std::vector<std::string> BagSource::issues() const {
  std::vector<std::string> all = issues_;
  for (const io::BagIssue& i : reader_->issues()) {
    if (all.size() >= 2 * kMaxIssues) break;
    all.push_back(i.file + " @ " + std::to_string(i.offset) +
                  (i.topic.empty() ? "" : " (" + i.topic + ")") + ": " + i.problem);
  }
  return all;
}

}  // namespace frlio::pipeline
