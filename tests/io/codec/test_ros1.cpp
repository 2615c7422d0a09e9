// ROS 1 wire codec: hand-derived layouts, round trips, seq handling, errors, transcoding to CDR.
#include <gtest/gtest.h>

#include <cstring>

#include "io/codec/cdr.hpp"
#include "io/codec/ros1.hpp"
#include "sample_messages.hpp"

namespace frlio::io::codec {
namespace {

using test::make_sample;
using Bytes = std::vector<uint8_t>;

TEST(Ros1Layout, HeaderHandDerived) {
  const msg::Header h{msg::Time{1, 2}, "ab"};
  const Bytes expected = {7, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 'a', 'b'};
  EXPECT_EQ(encode_ros1(h, 7), expected);
  msg::Header back;
  uint32_t seq = 0;
  ASSERT_TRUE(decode_ros1(expected, back, &seq).ok());
  EXPECT_EQ(back, h);
  EXPECT_EQ(seq, 7u);
}

TEST(Ros1Layout, ImuWithEightCharFrameIs320Bytes) {
  msg::Imu m = make_sample<msg::Imu>();
  m.header.frame_id = "imu_link";
  const Bytes b = encode_ros1(m, 42);
  ASSERT_EQ(b.size(), 320u);
  // No padding: orientation.x starts right after the 8-char frame id, at 12 + 4 + 8 = 24.
  double qx = 0;
  std::memcpy(&qx, b.data() + 24, 8);
  EXPECT_EQ(qx, m.orientation.x);
}

TEST(Ros1Layout, CustomMsgPackedPoints) {
  const msg::CustomMsg m = make_sample<msg::CustomMsg>();  // "livox_frame" (11), 2 points
  const Bytes b = encode_ros1(m);
  // Header 12 + 4 + 11 = 27, timebase 8, point_num 4, lidar_id 1, rsvd 3, n 4 = 47, 2 x 19.
  ASSERT_EQ(b.size(), 47u + 2 * 19);
  uint64_t timebase = 0;
  std::memcpy(&timebase, b.data() + 27, 8);
  EXPECT_EQ(timebase, m.timebase);
  uint32_t off1 = 0;
  std::memcpy(&off1, b.data() + 47 + 19, 4);
  EXPECT_EQ(off1, 5000u);
  EXPECT_EQ(b.back(), 3);  // last point's line
}

TEST(Ros1Layout, PointCloud2AndOdometrySizes) {
  // PointCloud2 "lidar", 2 fields "x"/"y", 16 data bytes:
  // 12+4+5 | 4+4 | 4 + 2*(4+1+4+1+4) | 1+4+4 | 4+16 | 1 = 21+8+32+9+20+1
  EXPECT_EQ(encode_ros1(make_sample<msg::PointCloud2>()).size(), 91u);
  msg::Odometry o = make_sample<msg::Odometry>();
  o.header.frame_id = "odom";
  o.child_frame_id = "base_link";
  // 12+4+4 | 4+9 | 43*8 | 42*8
  EXPECT_EQ(encode_ros1(o).size(), 20u + 13 + 344 + 336);
}

TEST(Ros1Layout, NestedHeadersGetSeqZero) {
  const msg::Path p = make_sample<msg::Path>();
  const Bytes b = encode_ros1(p, 99);
  uint32_t outer = 0, inner = 0;
  std::memcpy(&outer, b.data(), 4);
  // outer header: 12 + 4 + 3 ("map"), poses count 4, first PoseStamped header seq.
  std::memcpy(&inner, b.data() + 19 + 4, 4);
  EXPECT_EQ(outer, 99u);
  EXPECT_EQ(inner, 0u);
}

template <class T>
class Ros1AllTypes : public ::testing::Test {};
TYPED_TEST_SUITE(Ros1AllTypes, test::AllMessageTypes);

TYPED_TEST(Ros1AllTypes, RoundTrip) {
  const TypeParam m = make_sample<TypeParam>();
  const Bytes b = encode_ros1(m, 5);
  TypeParam back{};
  const DecodeResult r = decode_ros1(b, back);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_TRUE(back == m);
  EXPECT_EQ(encode_ros1(back, 5), b);  // byte-exact re-encode
}

TYPED_TEST(Ros1AllTypes, EveryTruncationAndAnyTrailingByteIsAnError) {
  const Bytes b = encode_ros1(make_sample<TypeParam>());
  for (std::size_t n = 0; n < b.size(); ++n) {
    TypeParam back{};
    const DecodeResult r = decode_ros1(std::span<const uint8_t>(b.data(), n), back);
    EXPECT_TRUE(r.error == DecodeError::kTruncated || r.error == DecodeError::kLengthTooLarge)
        << n << ": " << r.message();
  }
  Bytes longer = b;
  longer.push_back(0);
  TypeParam back{};
  EXPECT_EQ(decode_ros1(longer, back).error, DecodeError::kTrailingBytes);
}

TEST(Ros1Decode, HugeLengthsRejected) {
  Bytes b = encode_ros1(make_sample<msg::CustomMsg>());
  for (int i = 0; i < 4; ++i) b[43 + i] = 0xff;  // points count
  msg::CustomMsg m;
  const DecodeResult r = decode_ros1(b, m);
  EXPECT_EQ(r.error, DecodeError::kLengthTooLarge);
  EXPECT_EQ(r.field, "points");
  Bytes h = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff};
  msg::Header hd;
  EXPECT_EQ(decode_ros1(h, hd).error, DecodeError::kLengthTooLarge);
}

TEST(Ros1Transcode, ImuMatchesDirectCdrEncoding) {
  const msg::Imu m = make_sample<msg::Imu>();
  const TranscodeResult t = transcode_ros1_to_cdr("sensor_msgs/Imu", encode_ros1(m, 3));
  ASSERT_TRUE(t.status.ok()) << t.status.message();
  EXPECT_EQ(t.ros2_type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(t.cdr, encode_cdr(m));
}

TEST(Ros1Transcode, SupportedTypesAndLivoxPackages) {
  const msg::CustomMsg c = make_sample<msg::CustomMsg>();
  for (const char* type : {"livox_ros_driver/CustomMsg", "livox_ros_driver2/CustomMsg"}) {
    const TranscodeResult t = transcode_ros1_to_cdr(type, encode_ros1(c));
    ASSERT_TRUE(t.status.ok()) << type;
    EXPECT_EQ(t.ros2_type, "livox_ros_driver2/msg/CustomMsg");
    EXPECT_EQ(t.cdr, encode_cdr(c));
  }
  EXPECT_EQ(
      transcode_ros1_to_cdr("sensor_msgs/PointCloud2", encode_ros1(make_sample<msg::PointCloud2>()))
          .cdr,
      encode_cdr(make_sample<msg::PointCloud2>()));
  EXPECT_EQ(transcode_ros1_to_cdr("geometry_msgs/PoseStamped",
                                  encode_ros1(make_sample<msg::PoseStamped>()))
                .cdr,
            encode_cdr(make_sample<msg::PoseStamped>(), Endian::kLittle));
  const TranscodeResult be = transcode_ros1_to_cdr(
      "nav_msgs/Odometry", encode_ros1(make_sample<msg::Odometry>()), Endian::kBig);
  EXPECT_EQ(be.cdr, encode_cdr(make_sample<msg::Odometry>(), Endian::kBig));
  EXPECT_TRUE(transcode_ros1_to_cdr("tf/tfMessage", encode_ros1(make_sample<msg::TFMessage>()))
                  .status.ok());
  EXPECT_TRUE(is_ros1_transcodable("sensor_msgs/Imu"));
  EXPECT_TRUE(is_ros1_transcodable("tf2_msgs/TFMessage"));
  EXPECT_FALSE(is_ros1_transcodable("sensor_msgs/Image"));
  EXPECT_FALSE(is_ros1_transcodable("px4_msgs/VehicleOdometry"));
}

TEST(Ros1Transcode, UnsupportedAndCorruptInputs) {
  const TranscodeResult u = transcode_ros1_to_cdr("sensor_msgs/NavSatFix", Bytes{1, 2, 3});
  EXPECT_EQ(u.status.error, DecodeError::kUnsupportedType);
  EXPECT_NE(u.status.message().find("sensor_msgs/NavSatFix"), std::string::npos);
  EXPECT_TRUE(u.cdr.empty());
  const TranscodeResult bad = transcode_ros1_to_cdr("not-a-type", Bytes{});
  EXPECT_EQ(bad.status.error, DecodeError::kUnsupportedType);
  Bytes imu = encode_ros1(make_sample<msg::Imu>());
  imu.pop_back();
  const TranscodeResult trunc = transcode_ros1_to_cdr("sensor_msgs/Imu", imu);
  EXPECT_EQ(trunc.status.error, DecodeError::kTruncated);
  EXPECT_TRUE(trunc.cdr.empty());
}

TEST(Ros1Transcode, PointNumMismatchStillTranscodedAndReported) {
  msg::CustomMsg c = make_sample<msg::CustomMsg>();
  c.point_num = 9;
  const TranscodeResult t = transcode_ros1_to_cdr("livox_ros_driver/CustomMsg", encode_ros1(c));
  EXPECT_EQ(t.status.error, DecodeError::kInconsistent);
  EXPECT_EQ(t.cdr, encode_cdr(c));
}

}  // namespace
}  // namespace frlio::io::codec
