// io::msg -> core sensor type conversions (see sensor_conversions.hpp).
#include "io/codec/sensor_conversions.hpp"

#include <cmath>

#include "io/codec/cdr.hpp"

namespace frlio::io::codec {

namespace {
bool finite_xyz(float x, float y, float z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}
}  // namespace

core::ImuSample to_imu_sample(const msg::Imu& imu) {
  core::ImuSample s;
  s.t_ns = imu.header.stamp.to_ns();
  s.gyro_rad_s =
      Eigen::Vector3d(imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z);
  s.acc_raw = Eigen::Vector3d(imu.linear_acceleration.x, imu.linear_acceleration.y,
                              imu.linear_acceleration.z);
  return s;
}

LidarPacketResult to_lidar_packet(const msg::CustomMsg& custom) {
  LidarPacketResult out;
  out.report = to_lidar_packet(custom, out.packet);
  return out;
}

LidarConversionReport to_lidar_packet(const msg::CustomMsg& custom, core::LidarPacket& packet) {
  LidarConversionReport rep;
  rep.points_in = custom.points.size();
  rep.point_num_mismatch = custom.point_num != custom.points.size();
  rep.time_field = "offset_time";
  rep.time_base = PointTimeBase::kRelative;
  packet.points.clear();
  packet.stamp_ns = 0;
  // timebase is u64 ns; beyond int64 it cannot be a real time.
  if (custom.timebase > static_cast<uint64_t>(INT64_MAX / 2)) {
    rep.status.error = DecodeError::kInconsistent;
    rep.status.field = "timebase";
    rep.status.problem = "timebase " + std::to_string(custom.timebase) + " ns is not a valid time";
    return rep;
  }
  const auto timebase_ns = static_cast<int64_t>(custom.timebase);
  packet.stamp_ns = timebase_ns;
  // Sized once and filled by index: a push_back per point costs a capacity check each.
  packet.points.resize(custom.points.size());
  core::LidarPoint* q = packet.points.data();
  for (const msg::CustomPoint& p : custom.points) {
    if (!finite_xyz(p.x, p.y, p.z)) {
      ++rep.dropped_nonfinite;
      continue;
    }
    q->x_m = p.x;
    q->y_m = p.y;
    q->z_m = p.z;
    q->intensity = p.reflectivity;
    q->t_ns = timebase_ns + int64_t{p.offset_time};
    q->line = p.line;
    q->tag = p.tag;
    ++q;
  }
  packet.points.resize(static_cast<std::size_t>(q - packet.points.data()));
  rep.points_out = packet.points.size();
  return rep;
}

LidarPacketResult to_lidar_packet(const msg::PointCloud2& cloud, const PointTimePolicy& policy) {
  LidarPacketResult out;
  LidarConversionReport& rep = out.report;
  const PointCloud2View view(cloud);
  if (!view.ok()) {
    rep.status = view.status();
    return out;
  }
  const PointTimeField tf = view.time_field(policy);
  rep.time_field = tf.base == PointTimeBase::kNone ? "" : tf.field.name;
  rep.time_base = tf.base;
  rep.points_in = view.size();
  const int64_t stamp_ns = cloud.header.stamp.to_ns();
  out.packet.stamp_ns = stamp_ns;
  out.packet.points.reserve(view.size());
  const auto& intensity = view.intensity_field();
  const auto& ring = view.ring_field();
  for (std::size_t i = 0; i < view.size(); ++i) {
    const float x = view.x(i), y = view.y(i), z = view.z(i);
    if (!finite_xyz(x, y, z)) {
      ++rep.dropped_nonfinite;
      continue;
    }
    const std::optional<int64_t> t = view.point_time_ns(tf, i, stamp_ns);
    if (!t) {
      ++rep.dropped_bad_time;
      continue;
    }
    core::LidarPoint q;
    q.x_m = x;
    q.y_m = y;
    q.z_m = z;
    q.t_ns = *t;
    if (intensity) q.intensity = static_cast<float>(view.read(*intensity, i));
    if (ring) {
      const double r = view.read(*ring, i);
      q.line = (r >= 0 && r <= 255) ? static_cast<uint8_t>(r) : uint8_t{0};
    }
    out.packet.points.push_back(q);
  }
  rep.points_out = out.packet.points.size();
  return out;
}

msg::PointCloud2 to_point_cloud2(const msg::Header& header,
                                 std::span<const core::LidarPoint> points, bool with_time) {
  std::vector<XyziPoint> xyzi;
  std::vector<float> time_s;
  xyzi.reserve(points.size());
  if (with_time) time_s.reserve(points.size());
  const int64_t stamp_ns = header.stamp.to_ns();
  for (const core::LidarPoint& p : points) {
    xyzi.push_back({p.x_m, p.y_m, p.z_m, p.intensity});
    if (with_time)
      time_s.push_back(static_cast<float>(static_cast<double>(p.t_ns - stamp_ns) * 1e-9));
  }
  return build_point_cloud2(header, xyzi, time_s);
}

}  // namespace frlio::io::codec
