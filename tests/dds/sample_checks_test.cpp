#include "dds/sample_checks.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "io/codec/cdr.hpp"

namespace frlio::dds {
namespace {

io::msg::CustomMsg three_points() {
  io::msg::CustomMsg m;
  m.header.frame_id = "livox_frame";
  m.points.resize(3);
  for (std::size_t i = 0; i < 3; ++i) m.points[i].x = static_cast<float>(i);
  m.point_num = 3;
  return m;
}

TEST(SampleChecks, GoodCustomMsgPasses) {
  io::msg::CustomMsg out;
  const auto c = decode_and_check(io::codec::encode_cdr(three_points()), out);
  EXPECT_TRUE(c.ok()) << c.detail;
  EXPECT_EQ(out, three_points());
}

TEST(SampleChecks, PointNumMismatchIsInconsistent) {
  io::msg::CustomMsg m = three_points();
  m.point_num = 10;
  io::msg::CustomMsg out;
  const auto c = decode_and_check(io::codec::encode_cdr(m), out);
  EXPECT_EQ(c.reject, SampleReject::kInconsistent);
  EXPECT_NE(c.detail.find("point_num"), std::string::npos) << c.detail;
}

TEST(SampleChecks, NaNPointIsNonFinite) {
  io::msg::CustomMsg m = three_points();
  m.points[1].y = std::nanf("");
  io::msg::CustomMsg out;
  const auto c = decode_and_check(io::codec::encode_cdr(m), out);
  EXPECT_EQ(c.reject, SampleReject::kNonFinite);
  EXPECT_EQ(c.detail, "points[1].y is NaN");
}

TEST(SampleChecks, ImuInfinityIsNonFinite) {
  io::msg::Imu imu;
  imu.linear_acceleration.z = INFINITY;
  io::msg::Imu out;
  const auto c = decode_and_check(io::codec::encode_cdr(imu), out);
  EXPECT_EQ(c.reject, SampleReject::kNonFinite);
  EXPECT_EQ(c.detail, "linear_acceleration.z is infinite");
}

TEST(SampleChecks, TruncatedAndOversizedAreDecodeErrors) {
  std::vector<uint8_t> b = io::codec::encode_cdr(three_points());
  io::msg::CustomMsg out;
  std::vector<uint8_t> truncated(b.begin(), b.begin() + static_cast<long>(b.size() / 2));
  EXPECT_EQ(decode_and_check(truncated, out).reject, SampleReject::kDecode);
  // The points sequence length sits right before the points: claim 2^31 - 1 elements.
  // (CustomPoint: 19 bytes, padded to 20 between points; no padding after the last.)
  const std::size_t seq_len_at = b.size() - (2 * 20 + 19) - 4;
  ASSERT_EQ(b[seq_len_at], 3);
  b[seq_len_at] = 0xff;
  b[seq_len_at + 1] = 0xff;
  b[seq_len_at + 2] = 0xff;
  b[seq_len_at + 3] = 0x7f;
  const auto c = decode_and_check(b, out);
  EXPECT_EQ(c.reject, SampleReject::kDecode);
  EXPECT_NE(c.detail.find("points"), std::string::npos) << c.detail;
}

TEST(SampleChecks, VehicleOdometryNaNIsPx4InvalidMarkerNotAReject) {
  io::msg::VehicleOdometry v;  // q[0] = NaN by default
  io::msg::VehicleOdometry out;
  EXPECT_TRUE(decode_and_check(io::codec::encode_cdr(v), out).ok());
}

}  // namespace
}  // namespace frlio::dds
