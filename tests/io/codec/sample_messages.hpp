// Test helpers: populated instances of every codec message type (distinct, non-default values).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>

#include "io/codec/message_types.hpp"

namespace frlio::io::codec::test {

inline msg::Header sample_header(const std::string& frame = "base_link") {
  return msg::Header{msg::Time{1700000000, 123456789}, frame};
}

inline msg::Pose sample_pose(double k) {
  return msg::Pose{msg::Point{1.5 * k, -2.25 * k, 3.125 * k}, msg::Quaternion{0.1, -0.2, 0.3, 0.9}};
}

inline msg::TransformStamped sample_transform(const std::string& child) {
  return msg::TransformStamped{sample_header("odom"), child,
                               msg::Transform{{0.5, 0.25, -1.0}, {0.0, 0.0, 0.7071, 0.7071}}};
}

template <class T>
T make_sample();

template <>
inline msg::Time make_sample() {
  return msg::Time{-5, 999999999};
}
template <>
inline msg::Header make_sample() {
  return sample_header("lidar_link");
}
template <>
inline msg::Point make_sample() {
  return msg::Point{1.0, -2.0, 1e-300};
}
template <>
inline msg::Vector3 make_sample() {
  return msg::Vector3{-0.5, 4.0, 9.81};
}
template <>
inline msg::Quaternion make_sample() {
  return msg::Quaternion{0.5, 0.5, -0.5, 0.5};
}
template <>
inline msg::Pose make_sample() {
  return sample_pose(1.0);
}
template <>
inline msg::PoseWithCovariance make_sample() {
  msg::PoseWithCovariance m{sample_pose(2.0), {}};
  for (int i = 0; i < 36; ++i) m.covariance[i] = 0.01 * i - 0.1;
  return m;
}
template <>
inline msg::Twist make_sample() {
  return msg::Twist{{1, 2, 3}, {-0.1, -0.2, -0.3}};
}
template <>
inline msg::TwistWithCovariance make_sample() {
  msg::TwistWithCovariance m{msg::Twist{{4, 5, 6}, {0.4, 0.5, 0.6}}, {}};
  for (int i = 0; i < 36; ++i) m.covariance[i] = (i % 7 == 0) ? 0.5 : -1e-9 * i;
  return m;
}
template <>
inline msg::PoseStamped make_sample() {
  return msg::PoseStamped{sample_header("map"), sample_pose(3.0)};
}
template <>
inline msg::Transform make_sample() {
  return msg::Transform{{7, 8, 9}, {0, 1, 0, 0}};
}
template <>
inline msg::TransformStamped make_sample() {
  return sample_transform("base_link");
}
template <>
inline msg::Imu make_sample() {
  msg::Imu m;
  m.header = sample_header("imu");
  m.orientation = {0.01, 0.02, 0.03, 0.999};
  m.orientation_covariance = {-1, 0, 0, 0, 0, 0, 0, 0, 0};
  m.angular_velocity = {0.1, -0.2, 0.3};
  m.angular_velocity_covariance = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4};
  m.linear_acceleration = {0.02, -0.01, 1.0};
  m.linear_acceleration_covariance = {1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 2e-3};
  return m;
}
template <>
inline msg::PointField make_sample() {
  return msg::PointField{"intensity", 12, 7, 1};
}
template <>
inline msg::PointCloud2 make_sample() {
  msg::PointCloud2 m;
  m.header = sample_header("lidar");
  m.height = 1;
  m.width = 2;
  m.fields = {{"x", 0, msg::PointField::kFloat32, 1}, {"y", 4, msg::PointField::kFloat32, 1}};
  m.point_step = 8;
  m.row_step = 16;
  m.data = {0, 0, 128, 63, 0, 0, 0, 64, 0, 0, 64, 64, 0, 0, 128, 64};  // 1, 2, 3, 4 (float32 LE)
  m.is_dense = true;
  return m;
}
template <>
inline msg::CustomPoint make_sample() {
  return msg::CustomPoint{1000, 1.f, -2.f, 0.5f, 200, 0x10, 3};
}
template <>
inline msg::CustomMsg make_sample() {
  msg::CustomMsg m;
  m.header = sample_header("livox_frame");
  m.timebase = 1700000000123456789ull;
  m.point_num = 2;
  m.lidar_id = 1;
  m.rsvd = {0, 0, 0};
  m.points = {msg::CustomPoint{0, 1.f, 2.f, 3.f, 10, 0, 0},
              msg::CustomPoint{5000, -1.f, -2.f, -3.f, 255, 0x30, 3}};
  return m;
}
template <>
inline msg::Odometry make_sample() {
  msg::Odometry m;
  m.header = sample_header("odom");
  m.child_frame_id = "base_link";
  m.pose = make_sample<msg::PoseWithCovariance>();
  m.twist = make_sample<msg::TwistWithCovariance>();
  return m;
}
template <>
inline msg::Path make_sample() {
  msg::Path m;
  m.header = sample_header("map");
  for (int i = 0; i < 3; ++i) {
    m.poses.push_back(msg::PoseStamped{sample_header("map" + std::to_string(i)), sample_pose(i)});
  }
  return m;
}
template <>
inline msg::TFMessage make_sample() {
  return msg::TFMessage{{sample_transform("base_link"), sample_transform("lidar")}};
}
template <>
inline msg::KeyValue make_sample() {
  return msg::KeyValue{"rate_hz", "200.0"};
}
template <>
inline msg::DiagnosticStatus make_sample() {
  return msg::DiagnosticStatus{msg::DiagnosticStatus::kWarn,
                               "frlio: estimator",
                               "degenerate",
                               "mid360",
                               {{"rate_hz", "10"}, {"points", ""}}};
}
template <>
inline msg::DiagnosticArray make_sample() {
  msg::DiagnosticArray m;
  m.header = sample_header("");
  m.status = {make_sample<msg::DiagnosticStatus>(), msg::DiagnosticStatus{}};
  return m;
}
template <>
inline msg::VehicleOdometry make_sample() {
  msg::VehicleOdometry m;
  m.timestamp = 123456789012ull;
  m.timestamp_sample = 123456789000ull;
  m.pose_frame = msg::VehicleOdometry::kPoseFrameFrd;
  m.position = {1.f, 2.f, -3.f};
  m.q = {0.7071f, 0.f, 0.f, 0.7071f};
  m.velocity_frame = msg::VehicleOdometry::kVelocityFrameBodyFrd;
  m.velocity = {0.5f, std::numeric_limits<float>::quiet_NaN(), 0.f};
  m.angular_velocity = {0.01f, 0.02f, 0.03f};
  m.position_variance = {0.01f, 0.01f, 0.04f};
  m.orientation_variance = {0.001f, 0.001f, 0.002f};
  m.velocity_variance = {0.1f, 0.1f, 0.2f};
  m.reset_counter = 7;
  m.quality = -1;
  return m;
}

using AllMessageTypes =
    ::testing::Types<msg::Time, msg::Header, msg::Point, msg::Vector3, msg::Quaternion, msg::Pose,
                     msg::PoseWithCovariance, msg::Twist, msg::TwistWithCovariance,
                     msg::PoseStamped, msg::Transform, msg::TransformStamped, msg::Imu,
                     msg::PointField, msg::PointCloud2, msg::CustomPoint, msg::CustomMsg,
                     msg::Odometry, msg::Path, msg::TFMessage, msg::KeyValue, msg::DiagnosticStatus,
                     msg::DiagnosticArray, msg::VehicleOdometry>;

}  // namespace frlio::io::codec::test
