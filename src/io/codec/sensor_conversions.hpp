// Conversions from io::msg sensor messages to the estimator's core sensor types (and back for
// registered clouds). The only codec header that pulls in Eigen (via core/sensor_types.hpp).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "core/sensor_types.hpp"
#include "io/codec/point_cloud2_access.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/point_cloud2.hpp"

namespace frlio::io::codec {

/// msg::Imu -> core::ImuSample: t_ns = header.stamp, gyro = angular_velocity, acc_raw =
/// linear_acceleration unchanged (unit normalisation, e.g. Livox g, happens in core).
core::ImuSample to_imu_sample(const msg::Imu& imu);

/// What a LiDAR conversion kept and dropped, and why.
struct LidarConversionReport {
  DecodeResult status;                ///< not ok: the message could not be converted at all
  std::size_t points_in = 0;          ///< points in the message
  std::size_t points_out = 0;         ///< points in the packet
  std::size_t dropped_nonfinite = 0;  ///< NaN/Inf x, y or z
  std::size_t dropped_bad_time = 0;   ///< NaN/Inf per-point time
  bool point_num_mismatch = false;    ///< CustomMsg point_num != points.size() (points still used)
  std::string time_field;             ///< field the point times came from ("" = header stamp)
  PointTimeBase time_base = PointTimeBase::kNone;
};

/// A converted message.
struct LidarPacketResult {
  core::LidarPacket packet;
  LidarConversionReport report;
  [[nodiscard]] bool ok() const { return report.status.ok(); }
};

/// Livox CustomMsg -> packet: stamp = timebase, point t = timebase + offset_time,
/// intensity = reflectivity, line and tag copied. NaN/Inf points dropped and counted.
LidarPacketResult to_lidar_packet(const msg::CustomMsg& custom);
/// The same conversion into `packet`, reusing its point buffer (allocation-free once warm). On a
/// not-ok report the packet holds no points.
LidarConversionReport to_lidar_packet(const msg::CustomMsg& custom, core::LidarPacket& packet);

/// PointCloud2 -> packet: stamp = header.stamp, point times per `policy` (see PointTimePolicy),
/// intensity/reflectivity and ring/line when present. Invalid layouts give a not-ok report.
LidarPacketResult to_lidar_packet(const msg::PointCloud2& cloud,
                                  const PointTimePolicy& policy = {});

/// Registered points (e.g. world frame, /cloud_registered) -> PointCloud2 with x, y, z, intensity
/// and `time` (float32 s after header.stamp) if `with_time`.
msg::PointCloud2 to_point_cloud2(const msg::Header& header,
                                 std::span<const core::LidarPoint> points, bool with_time = true);

}  // namespace frlio::io::codec
