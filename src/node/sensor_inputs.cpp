// Conversions of live sensor messages, with the node's size limit.
#include "node/sensor_inputs.hpp"

#include "io/codec/sensor_conversions.hpp"

namespace frlio::node {
namespace {

LidarInput finish(io::codec::LidarPacketResult converted) {
  LidarInput in;
  if (!converted.ok()) {
    in.reject = LidarReject::kConversion;
    in.detail = converted.report.status.message();
    return in;
  }
  in.dropped_points = converted.report.dropped_nonfinite + converted.report.dropped_bad_time;
  if (converted.packet.points.empty()) {
    in.reject = LidarReject::kEmpty;
    in.detail = "no usable point (" + std::to_string(converted.report.points_in) + " in message)";
    return in;
  }
  in.packet = std::move(converted.packet);
  return in;
}

LidarInput oversized(std::size_t points, const InputLimits& limits) {
  LidarInput in;
  in.reject = LidarReject::kOversized;
  in.detail =
      std::to_string(points) + " points > limit " + std::to_string(limits.max_points_per_message);
  return in;
}

}  // namespace

const char* to_string(LidarReject reject) {
  switch (reject) {
    case LidarReject::kNone:
      return "none";
    case LidarReject::kOversized:
      return "oversized";
    case LidarReject::kConversion:
      return "conversion";
    case LidarReject::kEmpty:
      return "empty";
  }
  return "?";
}

LidarInput to_lidar_input(const io::msg::CustomMsg& msg, const InputLimits& limits) {
  if (msg.points.size() > limits.max_points_per_message) {
    return oversized(msg.points.size(), limits);
  }
  return finish(io::codec::to_lidar_packet(msg));
}

LidarInput to_lidar_input(const io::msg::PointCloud2& msg, const io::codec::PointTimePolicy& policy,
                          const InputLimits& limits) {
  // width * height in 64 bits: two uint32 fields of a hostile sample cannot overflow the check.
  const uint64_t points = uint64_t(msg.width) * uint64_t(msg.height);
  if (points > limits.max_points_per_message) return oversized(points, limits);
  return finish(io::codec::to_lidar_packet(msg, policy));
}

core::ImuSample to_imu_input(const io::msg::Imu& msg) {
  return io::codec::to_imu_sample(msg);
}

}  // namespace frlio::node
