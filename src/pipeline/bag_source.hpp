// Reads a bag's IMU and LiDAR topics and converts them to core types, in log-time order.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/input/preprocessor.hpp"
#include "core/sensor_types.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/codec/point_cloud2_access.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/point_cloud2.hpp"

namespace frlio::pipeline {

/// The LiDAR message type found on the LiDAR topic.
enum class LidarMessageType { kLivoxCustomMsg, kPointCloud2 };

/// One decoded sensor message.
struct SourceMessage {
  enum class Kind { kImu, kLidar };
  Kind kind = Kind::kImu;
  int64_t log_time_ns = 0;
  core::ImuSample imu;
  core::LidarPacket lidar;
};

/// What was read and what had to be skipped.
struct SourceStats {
  int64_t imu_messages = 0;
  int64_t lidar_messages = 0;
  int64_t decode_failures = 0;        ///< messages that could not be decoded (skipped)
  int64_t inconsistent_messages = 0;  ///< decoded with a consistency problem, still used
  int64_t dropped_points = 0;         ///< non-finite coordinates or times in conversions
};

/// Opens `path` (any format open_bag knows) and iterates two topics. Not thread-safe.
class BagSource {
 public:
  /// Throws io::BagError when the bag cannot be opened, and std::runtime_error naming the topic
  /// and the topics present when a topic is missing or has an unsupported type.
  BagSource(const std::string& path, const std::string& lidar_topic, const std::string& imu_topic,
            io::codec::PointTimePolicy time_policy = {});
  ~BagSource();

  /// Next IMU or LiDAR message; false at the end. Undecodable messages are skipped and recorded.
  bool next(SourceMessage& out);

  [[nodiscard]] LidarMessageType lidar_type() const { return lidar_type_; }
  [[nodiscard]] const std::string& lidar_type_name() const { return lidar_type_name_; }
  [[nodiscard]] const SourceStats& stats() const { return stats_; }
  /// Fraction of the bag's time span read so far, in [0, 1].
  [[nodiscard]] double progress() const;
  /// Bag duration (last − first log time), ns.
  [[nodiscard]] int64_t duration_ns() const;
  /// Messages on the IMU topic as the bag's index states them (0 when it does not say).
  [[nodiscard]] uint64_t imu_message_count() const { return imu_message_count_; }
  /// Decode problems ("topic @ log time: message") and the reader's own issues, bounded.
  [[nodiscard]] std::vector<std::string> issues() const;

 private:
  std::unique_ptr<io::BagReader> reader_;
  std::string lidar_topic_;
  std::string imu_topic_;
  io::codec::PointTimePolicy time_policy_;
  LidarMessageType lidar_type_ = LidarMessageType::kLivoxCustomMsg;
  std::string lidar_type_name_;
  bool ros1_ = false;
  int64_t last_log_ns_ = 0;
  uint64_t imu_message_count_ = 0;
  SourceStats stats_;
  std::vector<std::string> issues_;
  // Decoded messages, reused so that their buffers stay warm (no allocation per message).
  io::msg::Imu imu_msg_;
  io::msg::CustomMsg custom_msg_;
  io::msg::PointCloud2 cloud_msg_;
};

/// PointTimePolicy for PointCloud2 input: Velodyne/Ouster (lidar_type 2, 3) read the auto-detected
/// relative time field in preprocess.timestamp_unit, as FAST-LIO does; others auto-detect fully
/// (e.g. the Livox driver's absolute float64 `timestamp`).
io::codec::PointTimePolicy point_time_policy(const core::PreprocessParams& preprocess);

}  // namespace frlio::pipeline
