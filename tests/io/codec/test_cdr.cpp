// CDR codec: hand-derived byte layouts, interop.md verified sizes, round trips (LE and BE) of
// every type, truncation/absurd-length/garbage handling, NaN bit-exactness.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/codec/cdr.hpp"
#include "sample_messages.hpp"

namespace frlio::io::codec {
namespace {

using test::make_sample;
using Bytes = std::vector<uint8_t>;

uint32_t u32_le_at(const Bytes& b, std::size_t off) {
  return b[off] | (b[off + 1] << 8) | (b[off + 2] << 16) | (uint32_t{b[off + 3]} << 24);
}

TEST(CdrLayout, HeaderLittleEndianHandDerived) {
  const msg::Header h{msg::Time{1, 2}, "ab"};
  // 00 01 00 00 | sec=1 | nanosec=2 | len=3 'a' 'b' NUL   (no trailing pad)
  const Bytes expected = {0x00, 0x01, 0x00, 0x00, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 'a', 'b', 0};
  EXPECT_EQ(encode_cdr(h), expected);
}

TEST(CdrLayout, HeaderBigEndianHandDerived) {
  const msg::Header h{msg::Time{-2, 0x01020304}, ""};
  const Bytes expected = {0x00, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xfe, 0x01,
                          0x02, 0x03, 0x04, 0,    0,    0,    1,    0};
  EXPECT_EQ(encode_cdr(h, Endian::kBig), expected);
  msg::Header back;
  ASSERT_TRUE(decode_cdr(expected, back).ok());
  EXPECT_EQ(back, h);
}

TEST(CdrLayout, PointFieldAlignmentHandDerived) {
  const msg::PointField f{"x", 8, msg::PointField::kFloat32, 1};
  // len=2 'x' NUL, pad 2 to offset 8 (payload-relative), offset=8, datatype=7, pad 3, count=1
  const Bytes expected = {0x00, 0x01, 0x00, 0x00, 2, 0, 0, 0, 'x', 0, 0, 0,
                          8,    0,    0,    0,    7, 0, 0, 0, 1,   0, 0, 0};
  EXPECT_EQ(encode_cdr(f), expected);
}

TEST(CdrLayout, EightByteAlignmentIsRelativeToPayload) {
  // Header "a": payload 8 + 4 + 2 = 14, Pose doubles align to 16 (payload), i.e. byte 20 of buffer.
  const msg::PoseStamped p{msg::Header{{0, 0}, "a"}, test::sample_pose(1)};
  const Bytes b = encode_cdr(p);
  ASSERT_EQ(b.size(), 4u + 16 + 56);
  double x = 0;
  std::memcpy(&x, b.data() + 20, 8);
  EXPECT_EQ(x, 1.5);
  EXPECT_EQ(b[18], 0);
  EXPECT_EQ(b[19], 0);
}

TEST(CdrLayout, OdometryVerifiedSize724) {
  msg::Odometry m = make_sample<msg::Odometry>();
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  const Bytes b = encode_cdr(m);
  EXPECT_EQ(b.size(), 724u);
  // child_frame_id string ends at payload offset 34; pose starts at 40 (buffer 44).
  EXPECT_EQ(u32_le_at(b, 4 + 20), 10u);  // strlen("base_link") + NUL
  EXPECT_EQ(b[4 + 33], 0);
  for (int i = 34; i < 40; ++i) EXPECT_EQ(b[4 + i], 0) << i;
  double x = 0;
  std::memcpy(&x, b.data() + 4 + 40, 8);
  EXPECT_EQ(x, m.pose.pose.position.x);
}

TEST(CdrLayout, ImuVerifiedSize316) {
  msg::Imu m = make_sample<msg::Imu>();
  m.header.frame_id = "imu";
  EXPECT_EQ(encode_cdr(m).size(), 316u);
  EXPECT_EQ(encode_cdr(m, Endian::kBig).size(), 316u);
}

TEST(CdrLayout, PointCloud2VerifiedSize109) {
  const msg::PointCloud2 m = make_sample<msg::PointCloud2>();  // "lidar", fields x,y, 16 B data
  ASSERT_EQ(m.fields.size(), 2u);
  ASSERT_EQ(m.data.size(), 16u);
  EXPECT_EQ(encode_cdr(m).size(), 109u);
}

TEST(CdrLayout, CustomMsgVerifiedSize87AndOffsets) {
  const msg::CustomMsg m = make_sample<msg::CustomMsg>();  // "livox_frame", 2 points
  const Bytes b = encode_cdr(m);
  ASSERT_EQ(b.size(), 87u);
  uint64_t timebase = 0;
  std::memcpy(&timebase, b.data() + 4 + 24, 8);
  EXPECT_EQ(timebase, m.timebase);
  EXPECT_EQ(u32_le_at(b, 4 + 32), 2u);  // point_num
  EXPECT_EQ(b[4 + 36], 1);              // lidar_id
  EXPECT_EQ(u32_le_at(b, 4 + 40), 2u);  // points length
  // First point at 44 takes 20 bytes (19 + 1 pad), the last ends at 44 + 20 + 19 = 83.
  EXPECT_EQ(u32_le_at(b, 4 + 44), 0u);
  EXPECT_EQ(b[4 + 63], 0);  // padding after point 0's line byte
  EXPECT_EQ(u32_le_at(b, 4 + 64), 5000u);
  EXPECT_EQ(b[4 + 82], 3);  // last point's line = the last byte
}

TEST(CdrLayout, VehicleOdometryPayload114) {
  const msg::VehicleOdometry m = make_sample<msg::VehicleOdometry>();
  const Bytes b = encode_cdr(m);
  ASSERT_EQ(b.size() - kCdrHeaderSize, 114u);
  // timestamp 0, timestamp_sample 8, pose_frame 16, position 20 (pad 3), q 32, velocity_frame 48,
  // velocity 52, angular_velocity 64, variances 76/88/100, reset_counter 112, quality 113.
  EXPECT_EQ(b[4 + 16], msg::VehicleOdometry::kPoseFrameFrd);
  float px = 0;
  std::memcpy(&px, b.data() + 4 + 20, 4);
  EXPECT_EQ(px, 1.f);
  EXPECT_EQ(b[4 + 48], msg::VehicleOdometry::kVelocityFrameBodyFrd);
  EXPECT_EQ(b[4 + 112], 7);
  EXPECT_EQ(static_cast<int8_t>(b[4 + 113]), -1);
}

TEST(CdrLayout, EncodeReusesOutputVector) {
  Bytes out(1000, 0xAB);
  encode_cdr(make_sample<msg::Header>(), out);
  EXPECT_EQ(out, encode_cdr(make_sample<msg::Header>()));
}

template <class T>
class CdrAllTypes : public ::testing::Test {};
TYPED_TEST_SUITE(CdrAllTypes, test::AllMessageTypes);

TYPED_TEST(CdrAllTypes, RoundTripLittleAndBigEndian) {
  const TypeParam m = make_sample<TypeParam>();
  for (Endian e : {Endian::kLittle, Endian::kBig}) {
    const Bytes b = encode_cdr(m, e);
    EXPECT_EQ(b[1], e == Endian::kLittle ? 1 : 0);
    TypeParam back{};
    const DecodeResult r = decode_cdr(b, back);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_TRUE(back == m);
  }
}

TYPED_TEST(CdrAllTypes, BigAndLittleEndianHaveSameSize) {
  const TypeParam m = make_sample<TypeParam>();
  EXPECT_EQ(encode_cdr(m, Endian::kLittle).size(), encode_cdr(m, Endian::kBig).size());
}

TYPED_TEST(CdrAllTypes, EveryTruncationIsACleanError) {
  const TypeParam m = make_sample<TypeParam>();
  for (Endian e : {Endian::kLittle, Endian::kBig}) {
    const Bytes b = encode_cdr(m, e);
    for (std::size_t n = 0; n < b.size(); ++n) {
      TypeParam back{};
      const DecodeResult r = decode_cdr(std::span<const uint8_t>(b.data(), n), back);
      EXPECT_FALSE(r.ok()) << "prefix " << n << " of " << b.size();
      if (n < kCdrHeaderSize) {
        EXPECT_EQ(r.error, DecodeError::kBadEncapsulation);
      } else {
        EXPECT_TRUE(r.error == DecodeError::kTruncated || r.error == DecodeError::kLengthTooLarge)
            << r.message();
        EXPECT_LE(r.offset, n);
      }
    }
  }
}

TYPED_TEST(CdrAllTypes, TrailingPaddingUpToThreeBytesAccepted) {
  const TypeParam m = make_sample<TypeParam>();
  Bytes b = encode_cdr(m);
  b.insert(b.end(), 3, 0);
  TypeParam back{};
  EXPECT_TRUE(decode_cdr(b, back).ok());
  b.push_back(0);
  EXPECT_EQ(decode_cdr(b, back).error, DecodeError::kTrailingBytes);
}

TEST(CdrDecode, BadEncapsulationIds) {
  msg::Header h;
  for (const Bytes& b : {Bytes{0x00, 0x02, 0, 0}, Bytes{0x00, 0x07, 0, 0, 0, 0, 0, 0},
                         Bytes{0x01, 0x01, 0, 0}, Bytes{}}) {
    EXPECT_EQ(decode_cdr(b, h).error, DecodeError::kBadEncapsulation);
  }
}

TEST(CdrDecode, FourGigabyteStringLengthRejectedBeforeAllocation) {
  Bytes b = {0x00, 0x01, 0x00, 0x00, 1, 0, 0, 0, 2, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 'a', 0};
  msg::Header h;
  const DecodeResult r = decode_cdr(b, h);
  EXPECT_EQ(r.error, DecodeError::kLengthTooLarge);
  EXPECT_EQ(r.field, "frame_id");
  EXPECT_EQ(r.offset, 16u);
  EXPECT_TRUE(h.frame_id.empty());
  EXPECT_NE(r.message().find("frame_id"), std::string::npos);
}

TEST(CdrDecode, FourGigaElementSequencesRejected) {
  // PointCloud2 with data length 0xFFFFFFFF; CustomMsg with 0xFFFFFFFF points; Path with huge
  // poses.
  {
    Bytes b = encode_cdr(make_sample<msg::PointCloud2>());
    const std::size_t data_len_at = 109 - 1 - 16 - 4;
    ASSERT_EQ(u32_le_at(b, data_len_at), 16u);
    b[data_len_at] = b[data_len_at + 1] = b[data_len_at + 2] = b[data_len_at + 3] = 0xff;
    msg::PointCloud2 m;
    const DecodeResult r = decode_cdr(b, m);
    EXPECT_EQ(r.error, DecodeError::kLengthTooLarge);
    EXPECT_EQ(r.field, "data");
    EXPECT_TRUE(m.data.empty());
  }
  {
    Bytes b = encode_cdr(make_sample<msg::CustomMsg>());
    for (int i = 0; i < 4; ++i) b[4 + 40 + i] = 0xff;
    msg::CustomMsg m;
    const DecodeResult r = decode_cdr(b, m);
    EXPECT_EQ(r.error, DecodeError::kLengthTooLarge);
    EXPECT_EQ(r.field, "points");
    EXPECT_TRUE(m.points.empty());
  }
  {
    // A CustomMsg claiming 3 points of >= 19 bytes where only 39 bytes remain.
    Bytes b = encode_cdr(make_sample<msg::CustomMsg>());
    b[4 + 40] = 3;
    msg::CustomMsg m;
    EXPECT_EQ(decode_cdr(b, m).error, DecodeError::kLengthTooLarge);
  }
}

TEST(CdrDecode, MissingNulAndZeroLengthStrings) {
  msg::Header h;
  Bytes no_nul = {0x00, 0x01, 0x00, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 'a', 'b'};
  EXPECT_EQ(decode_cdr(no_nul, h).error, DecodeError::kBadString);
  Bytes zero_len = {0x00, 0x01, 0x00, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(decode_cdr(zero_len, h).error, DecodeError::kBadString);
}

TEST(CdrDecode, FailurePathNamesNestedSequenceElement) {
  Bytes b = encode_cdr(make_sample<msg::Path>());
  b.resize(b.size() - 4);  // inside the last pose's orientation.w
  msg::Path p;
  const DecodeResult r = decode_cdr(b, p);
  EXPECT_EQ(r.error, DecodeError::kTruncated);
  EXPECT_EQ(r.field, "poses[2].pose.orientation.w");
}

TEST(CdrDecode, CustomMsgPointNumMismatchIsCountableAndDecoded) {
  msg::CustomMsg m = make_sample<msg::CustomMsg>();
  m.point_num = 5;
  msg::CustomMsg back;
  const DecodeResult r = decode_cdr(encode_cdr(m), back);
  EXPECT_EQ(r.error, DecodeError::kInconsistent);
  EXPECT_EQ(r.field, "point_num");
  EXPECT_EQ(back, m);  // fully decoded
}

TEST(CdrDecode, PointCloud2SizeChecks) {
  msg::PointCloud2 m = make_sample<msg::PointCloud2>();
  msg::PointCloud2 back;
  m.row_step = 8;  // < width * point_step
  EXPECT_EQ(decode_cdr(encode_cdr(m), back).field, "row_step");
  m = make_sample<msg::PointCloud2>();
  m.data.pop_back();
  EXPECT_EQ(decode_cdr(encode_cdr(m), back).field, "data");
  m = make_sample<msg::PointCloud2>();
  m.height = 2;  // would need 32 bytes
  EXPECT_EQ(decode_cdr(encode_cdr(m), back).error, DecodeError::kInconsistent);
  m.width = 0x80000000u;  // width * point_step overflows 32 bits: still caught
  m.height = 1;
  EXPECT_EQ(decode_cdr(encode_cdr(m), back).error, DecodeError::kInconsistent);
}

TEST(CdrDecode, NanPayloadsPassBitExact) {
  msg::Imu m = make_sample<msg::Imu>();
  const double odd_nan = std::bit_cast<double>(uint64_t{0x7ff8dead00beef01ull});
  m.linear_acceleration.x = odd_nan;
  m.angular_velocity.y = -std::numeric_limits<double>::infinity();
  for (Endian e : {Endian::kLittle, Endian::kBig}) {
    msg::Imu back;
    ASSERT_TRUE(decode_cdr(encode_cdr(m, e), back).ok());
    EXPECT_EQ(std::bit_cast<uint64_t>(back.linear_acceleration.x), 0x7ff8dead00beef01ull);
    EXPECT_EQ(back.angular_velocity.y, -std::numeric_limits<double>::infinity());
  }
  msg::CustomMsg c = make_sample<msg::CustomMsg>();
  c.points[1].x = std::bit_cast<float>(uint32_t{0x7fc01234u});
  msg::CustomMsg cback;
  ASSERT_TRUE(decode_cdr(encode_cdr(c, Endian::kBig), cback).ok());
  EXPECT_EQ(std::bit_cast<uint32_t>(cback.points[1].x), 0x7fc01234u);
}

TEST(CdrDecode, RandomGarbageNeverCrashes) {
  uint64_t s = 0x9E3779B97F4A7C15ull;
  for (int trial = 0; trial < 2000; ++trial) {
    Bytes b(4 + (trial % 300));
    for (auto& x : b) {
      s ^= s << 13;
      s ^= s >> 7;
      s ^= s << 17;
      x = static_cast<uint8_t>(s);
    }
    b[0] = 0;
    b[1] = trial % 2;
    msg::Odometry o;
    msg::PointCloud2 p;
    msg::DiagnosticArray d;
    (void)decode_cdr(b, o);
    (void)decode_cdr(b, p);
    (void)decode_cdr(b, d);
  }
}

TEST(CdrTypeNames, Ros2Names) {
  EXPECT_STREQ(ros2_type_name<msg::Imu>(), "sensor_msgs/msg/Imu");
  EXPECT_STREQ(ros2_type_name<msg::CustomMsg>(), "livox_ros_driver2/msg/CustomMsg");
  EXPECT_STREQ(ros2_type_name<msg::VehicleOdometry>(), "px4_msgs/msg/VehicleOdometry");
  EXPECT_STREQ(ros2_type_name<msg::TFMessage>(), "tf2_msgs/msg/TFMessage");
}

}  // namespace
}  // namespace frlio::io::codec
