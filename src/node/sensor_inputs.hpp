// Received sensor messages → core types for the runtime, with the node's own limits on top of the
// subscriber's checks (decode, point_num consistency, NaN): oversized messages and messages that
// convert to nothing are rejected with a reason, never handed to the estimator.
#pragma once

#include <cstddef>
#include <string>

#include "core/sensor_types.hpp"
#include "io/codec/point_cloud2_access.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/point_cloud2.hpp"

namespace frlio::node {

struct InputLimits {
  /// A Mid-360 packet holds ~2 k points, a 128-beam scan ~260 k; more means a corrupt sender.
  std::size_t max_points_per_message = 1'000'000;
};

/// Why a LiDAR message was not used.
enum class LidarReject { kNone, kOversized, kConversion, kEmpty };
[[nodiscard]] const char* to_string(LidarReject reject);

struct LidarInput {
  LidarReject reject = LidarReject::kNone;
  std::string detail;  ///< e.g. "1200000 points > limit 1000000"
  core::LidarPacket packet;
  std::size_t dropped_points = 0;  ///< non-finite points or times dropped inside a used message
  [[nodiscard]] bool ok() const { return reject == LidarReject::kNone; }
};

/// Livox CustomMsg (already decoded and checked by the subscriber) → packet.
[[nodiscard]] LidarInput to_lidar_input(const io::msg::CustomMsg& msg, const InputLimits& limits);
/// PointCloud2 → packet; per-point times per `policy` (pipeline::point_time_policy of the config).
[[nodiscard]] LidarInput to_lidar_input(const io::msg::PointCloud2& msg,
                                        const io::codec::PointTimePolicy& policy,
                                        const InputLimits& limits);
/// sensor_msgs/Imu → sample (the subscriber already refused NaN/Inf values).
[[nodiscard]] core::ImuSample to_imu_input(const io::msg::Imu& msg);

}  // namespace frlio::node
