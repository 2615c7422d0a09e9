#include "dds/px4_conversion.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace frlio::dds {
namespace {

using io::msg::VehicleOdometry;

std::array<float, 3> world_to_ned(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.y()), static_cast<float>(v.x()), static_cast<float>(-v.z())};
}

std::array<float, 3> body_to_frd(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(-v.y()), static_cast<float>(-v.z())};
}

std::array<float, 3> swapped_xy(double x, double y, double z) {
  return {static_cast<float>(y), static_cast<float>(x), static_cast<float>(z)};
}

}  // namespace

std::array<double, 4> enu_flu_to_ned_frd(const std::array<double, 4>& q) {
  const double h = std::sqrt(0.5);
  const Eigen::Quaterniond q_ned_enu(0.0, h, h, 0.0);
  const Eigen::Quaterniond q_flu_frd(0.0, 1.0, 0.0, 0.0);
  const Eigen::Quaterniond q_enu_flu(q[0], q[1], q[2], q[3]);
  Eigen::Quaterniond r = q_ned_enu * q_enu_flu * q_flu_frd;
  if (r.w() < 0.0) r.coeffs() = -r.coeffs();
  return {r.w(), r.x(), r.y(), r.z()};
}

VehicleOdometry to_vehicle_odometry(const flight::FlightOutput& output, uint64_t now_us,
                                    const Px4OdometryOptions& options) {
  VehicleOdometry m;
  m.timestamp = now_us;
  m.timestamp_sample = output.t_ns > 0 ? static_cast<uint64_t>(output.t_ns / 1000) : 0;
  m.pose_frame = options.world_is_north_aligned ? VehicleOdometry::kPoseFrameNed
                                                : VehicleOdometry::kPoseFrameFrd;
  m.velocity_frame = VehicleOdometry::kVelocityFrameBodyFrd;
  m.reset_counter = static_cast<uint8_t>(output.reset_counter & 0xffU);

  const auto& P = output.pose_covariance;
  const auto& T = output.twist_covariance;
  m.position_variance = swapped_xy(P(0, 0), P(1, 1), P(2, 2));
  m.orientation_variance = swapped_xy(P(3, 3), P(4, 4), P(5, 5));
  m.velocity_variance = {static_cast<float>(T(0, 0)), static_cast<float>(T(1, 1)),
                         static_cast<float>(T(2, 2))};

  if (output.health == flight::Health::kInvalid) {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    m.position = {nan, nan, nan};
    m.q = {nan, nan, nan, nan};
    m.velocity = {nan, nan, nan};
    m.angular_velocity = {nan, nan, nan};
    m.quality = 0;
    return m;
  }
  m.position = world_to_ned(output.p_w_i);
  const Eigen::Quaterniond q = output.q_w_i.normalized();
  const auto q_ned = enu_flu_to_ned_frd({q.w(), q.x(), q.y(), q.z()});
  for (int i = 0; i < 4; ++i) m.q[i] = static_cast<float>(q_ned[i]);
  m.velocity = body_to_frd(output.v_i);
  m.angular_velocity = body_to_frd(output.omega_i);
  switch (output.health) {
    case flight::Health::kCorrected:
      m.quality = options.quality_corrected;
      break;
    case flight::Health::kDegraded:
      m.quality = options.quality_degraded;
      break;
    default:
      m.quality = options.quality_imu_only;
  }
  return m;
}

}  // namespace frlio::dds
