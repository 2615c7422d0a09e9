// Conversions to core sensor types: IMU, Livox CustomMsg, PointCloud2 time policies, NaN drops.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/codec/sensor_conversions.hpp"
#include "sample_messages.hpp"

namespace frlio::io::codec {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(SensorConversions, ImuKeepsAccelerationUnits) {
  msg::Imu m = test::make_sample<msg::Imu>();
  m.linear_acceleration = {0.01, -0.02, 1.0};  // Livox: g
  const core::ImuSample s = to_imu_sample(m);
  EXPECT_EQ(s.t_ns, 1700000000123456789);
  EXPECT_EQ(s.acc_raw.z(), 1.0);
  EXPECT_EQ(s.acc_raw.y(), -0.02);
  EXPECT_EQ(s.gyro_rad_s.x(), 0.1);
  EXPECT_EQ(s.gyro_rad_s.y(), -0.2);
}

TEST(SensorConversions, CustomMsgTimesAndNanDrops) {
  msg::CustomMsg m = test::make_sample<msg::CustomMsg>();
  m.points.push_back({7000, kNan, 0, 0, 1, 0, 0});
  m.points.push_back({8000, 1, kInf, 0, 1, 0, 0});
  m.point_num = 4;
  const LidarPacketResult r = to_lidar_packet(m);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.packet.stamp_ns, static_cast<int64_t>(m.timebase));
  ASSERT_EQ(r.packet.points.size(), 2u);
  EXPECT_EQ(r.report.points_in, 4u);
  EXPECT_EQ(r.report.points_out, 2u);
  EXPECT_EQ(r.report.dropped_nonfinite, 2u);
  EXPECT_FALSE(r.report.point_num_mismatch);
  const core::LidarPoint& p = r.packet.points[1];
  EXPECT_EQ(p.t_ns, static_cast<int64_t>(m.timebase) + 5000);
  EXPECT_EQ(p.x_m, -1.f);
  EXPECT_EQ(p.intensity, 255.f);
  EXPECT_EQ(p.line, 3);
  EXPECT_EQ(p.tag, 0x30);
  m.point_num = 3;
  EXPECT_TRUE(to_lidar_packet(m).report.point_num_mismatch);
  m.timebase = UINT64_MAX;
  EXPECT_FALSE(to_lidar_packet(m).ok());
}

std::vector<core::LidarPoint> sample_points(int64_t stamp_ns) {
  std::vector<core::LidarPoint> pts;
  for (int i = 0; i < 5; ++i) {
    core::LidarPoint p;
    p.x_m = 1.f + i;
    p.y_m = -0.5f * i;
    p.z_m = 0.25f;
    p.intensity = 10.f * i;
    p.t_ns = stamp_ns + 10'000'000 * i;  // 0..40 ms
    pts.push_back(p);
  }
  return pts;
}

TEST(SensorConversions, PointCloud2RoundTripWithVelodyneTime) {
  const msg::Header h{msg::Time{1700000000, 500000000}, "lidar"};
  const int64_t stamp = h.stamp.to_ns();
  const auto pts = sample_points(stamp);
  const LidarPacketResult r = to_lidar_packet(to_point_cloud2(h, pts, true));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.report.time_field, "time");
  EXPECT_EQ(r.report.time_base, PointTimeBase::kRelative);
  ASSERT_EQ(r.packet.points.size(), pts.size());
  EXPECT_EQ(r.packet.stamp_ns, stamp);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(r.packet.points[i].x_m, pts[i].x_m);
    EXPECT_EQ(r.packet.points[i].intensity, pts[i].intensity);
    // float32 seconds below 0.05 s resolve to < 4 ns.
    EXPECT_NEAR(double(r.packet.points[i].t_ns - pts[i].t_ns), 0.0, 4.0);
  }
}

TEST(SensorConversions, PointCloud2NanPointsAndNanTimesDroppedSeparately) {
  const msg::Header h{msg::Time{10, 0}, "lidar"};
  auto pts = sample_points(h.stamp.to_ns());
  pts[1].x_m = kNan;
  pts[3].z_m = -kInf;
  msg::PointCloud2 c = to_point_cloud2(h, pts, true);
  // Poison point 4's time field (float32 at offset 16 of a 20-byte point).
  const float nan = kNan;
  std::memcpy(c.data.data() + 4 * 20 + 16, &nan, 4);
  const LidarPacketResult r = to_lidar_packet(c);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.report.points_in, 5u);
  EXPECT_EQ(r.report.dropped_nonfinite, 2u);
  EXPECT_EQ(r.report.dropped_bad_time, 1u);
  EXPECT_EQ(r.report.points_out, 2u);
  EXPECT_EQ(r.packet.points[1].x_m, pts[2].x_m);
}

TEST(SensorConversions, PointCloud2FastLioMillisecondOverride) {
  // A `time` field holding milliseconds (some drivers), read with timestamp_unit = 1.
  const msg::Header h{msg::Time{10, 0}, "lidar"};
  std::vector<XyziPoint> xyzi = {{1, 1, 1, 0}, {2, 2, 2, 0}};
  std::vector<float> t_ms = {0.f, 25.f};
  const msg::PointCloud2 c = build_point_cloud2(h, xyzi, t_ms);
  PointTimePolicy p;
  p.mode = PointTimePolicy::Mode::kRelativeUnit;
  p.unit = TimeUnit::kMilliseconds;
  const LidarPacketResult r = to_lidar_packet(c, p);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.packet.points[1].t_ns, h.stamp.to_ns() + 25'000'000);
}

TEST(SensorConversions, PointCloud2WithoutTimeUsesHeaderStamp) {
  const msg::Header h{msg::Time{3, 7}, "lidar"};
  const LidarPacketResult r = to_lidar_packet(to_point_cloud2(h, sample_points(0), false));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.report.time_field, "");
  EXPECT_EQ(r.report.time_base, PointTimeBase::kNone);
  for (const auto& p : r.packet.points) EXPECT_EQ(p.t_ns, h.stamp.to_ns());
}

TEST(SensorConversions, InvalidCloudIsReportedNotConverted) {
  msg::PointCloud2 c = test::make_sample<msg::PointCloud2>();  // no z
  const LidarPacketResult r = to_lidar_packet(c);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.report.status.error, DecodeError::kInconsistent);
  EXPECT_TRUE(r.packet.points.empty());
}

}  // namespace
}  // namespace frlio::io::codec
