// Building blocks of the live node without DDS traffic: input limits and conversions, and the
// diagnostics levels a ROS user reads.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "node/live_node.hpp"
#include "node/node_status.hpp"
#include "node/sensor_inputs.hpp"

namespace frlio::node {
namespace {

io::msg::CustomMsg custom_with(std::size_t n) {
  io::msg::CustomMsg m;
  m.timebase = 1'000'000'000;
  m.point_num = static_cast<uint32_t>(n);
  m.points.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    m.points[k].x = 1.0f + float(k);
    m.points[k].offset_time = static_cast<uint32_t>(k * 1000);
  }
  return m;
}

TEST(NodeInputs, CustomMsgConvertsWithAbsolutePointTimes) {
  const LidarInput in = to_lidar_input(custom_with(3), InputLimits{});
  ASSERT_TRUE(in.ok()) << in.detail;
  ASSERT_EQ(in.packet.points.size(), 3u);
  EXPECT_EQ(in.packet.points[2].t_ns, 1'000'002'000);
  EXPECT_FLOAT_EQ(in.packet.points[2].x_m, 3.0f);
}

TEST(NodeInputs, OversizedMessagesAreRejectedWithTheNumbers) {
  InputLimits limits;
  limits.max_points_per_message = 10;
  const LidarInput in = to_lidar_input(custom_with(11), limits);
  EXPECT_EQ(in.reject, LidarReject::kOversized);
  EXPECT_NE(in.detail.find("11 points > limit 10"), std::string::npos) << in.detail;

  io::msg::PointCloud2 cloud;  // hostile sizes: the product must not overflow the check
  cloud.width = 0xFFFFFFFFu;
  cloud.height = 0xFFFFFFFFu;
  EXPECT_EQ(to_lidar_input(cloud, {}, limits).reject, LidarReject::kOversized);
}

TEST(NodeInputs, AllPointsNonFiniteIsUnusableNotAnEmptyScan) {
  io::msg::CustomMsg m = custom_with(2);
  for (auto& p : m.points) p.x = std::numeric_limits<float>::quiet_NaN();
  const LidarInput in = to_lidar_input(m, InputLimits{});
  EXPECT_EQ(in.reject, LidarReject::kEmpty);
  EXPECT_EQ(in.dropped_points, 2u);
}

TEST(NodeInputs, InconsistentPointCloud2IsAConversionReject) {
  io::msg::PointCloud2 cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.point_step = 16;
  cloud.row_step = 32;
  cloud.data.resize(8);  // shorter than the header promises, and no x/y/z fields
  const LidarInput in = to_lidar_input(cloud, {}, InputLimits{});
  EXPECT_EQ(in.reject, LidarReject::kConversion);
  EXPECT_FALSE(in.detail.empty());
}

TEST(NodeInputs, LidarMessageNames) {
  EXPECT_EQ(parse_lidar_message("auto"), LidarMessage::kAuto);
  EXPECT_EQ(parse_lidar_message("pointcloud2"), LidarMessage::kPointCloud2);
  EXPECT_FALSE(parse_lidar_message("velodyne").has_value());
}

NodeStatus running_status() {
  NodeStatus st;
  st.window_s = 1.0;
  st.imu.topic = "/livox/imu";
  st.imu.publishers = 1;
  st.lidar.topic = "/livox/lidar";
  st.lidar.publishers = 1;
  st.outputs.has_output = true;
  st.outputs.health = flight::Health::kCorrected;
  st.odom_rate_hz = 200;
  return st;
}

const io::msg::DiagnosticStatus& find(const io::msg::DiagnosticArray& a, const std::string& name) {
  for (const auto& s : a.status)
    if (s.name == name) return s;
  throw std::runtime_error("no status " + name);
}

std::string value(const io::msg::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.key == key) return kv.value;
  return "<missing>";
}

TEST(NodeDiagnostics, LevelsFollowHealthAndInputs) {
  using io::msg::DiagnosticStatus;
  NodeStatus st = running_status();
  auto a = to_diagnostics(st, 5'000'000'000, "frlio");
  EXPECT_EQ(a.header.stamp.sec, 5);
  EXPECT_EQ(find(a, "frlio: odometry").level, DiagnosticStatus::kOk);
  EXPECT_EQ(value(find(a, "frlio: odometry"), "health"), "corrected");
  EXPECT_EQ(find(a, "frlio: inputs").level, DiagnosticStatus::kOk);

  st.outputs.health = flight::Health::kDegraded;
  a = to_diagnostics(st, 0, "frlio");
  EXPECT_EQ(find(a, "frlio: odometry").level, DiagnosticStatus::kWarn);
  EXPECT_EQ(value(find(a, "frlio: odometry"), "health"), "degraded");

  st.outputs.health = flight::Health::kImuOnly;
  st.outputs.correction_age_s = 1.5;
  st.lidar.publishers = 0;
  a = to_diagnostics(st, 0, "frlio");
  EXPECT_EQ(find(a, "frlio: odometry").level, DiagnosticStatus::kWarn);
  EXPECT_NE(find(a, "frlio: odometry").message.find("imu_only"), std::string::npos);
  EXPECT_EQ(find(a, "frlio: inputs").level, DiagnosticStatus::kWarn);

  st.outputs.health = flight::Health::kInvalid;
  EXPECT_EQ(find(to_diagnostics(st, 0, "frlio"), "frlio: odometry").level,
            DiagnosticStatus::kError);

  st.odom_rate_hz = 0;  // IMU stopped: nothing new in the window
  st.imu.publishers = 0;
  a = to_diagnostics(st, 0, "frlio");
  EXPECT_EQ(find(a, "frlio: odometry").level, DiagnosticStatus::kStale);
  EXPECT_EQ(find(a, "frlio: inputs").level, DiagnosticStatus::kError);
}

TEST(NodeDiagnostics, CountersAndLatencyAreReported) {
  NodeStatus st = running_status();
  st.lidar.rejected_inconsistent = 2;
  st.lidar.rejected_oversized = 1;
  st.lidar.last_reject = "/livox/lidar: point_num 10 != 3 points";
  st.latency.count = 200;
  st.latency.p50_us = 41.25;
  st.latency.p99_us = 120.0;
  const auto a = to_diagnostics(st, 0, "frlio");
  EXPECT_EQ(value(find(a, "frlio: inputs"), "lidar.rejected"), "3");
  EXPECT_EQ(value(find(a, "frlio: inputs"), "lidar.last_reject"), st.lidar.last_reject);
  EXPECT_EQ(value(find(a, "frlio: odometry"), "latency_p50_us"), "41.2");
  EXPECT_EQ(value(find(a, "frlio: odometry"), "latency_p99_us"), "120.0");
  EXPECT_NE(to_summary_line(st).find("rejected 3"), std::string::npos);
}

}  // namespace
}  // namespace frlio::node
