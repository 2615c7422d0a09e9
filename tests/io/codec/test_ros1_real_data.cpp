// ROS 1 decoding of real messages (AR.Drone Imu + Odometry from a robot_localization test bag).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/codec/cdr.hpp"
#include "io/codec/ros1.hpp"

namespace frlio::io::codec {
namespace {

struct RawMessage {
  std::string topic, type, md5;
  std::vector<uint8_t> bytes;
};

std::vector<RawMessage> load_samples() {
  std::ifstream in(std::string(FRLIO_SOURCE_DIR) + "/tests/io/codec/data/ardrone_ros1_samples.txt");
  std::vector<RawMessage> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    RawMessage m;
    std::string hex;
    ls >> m.topic >> m.type >> m.md5 >> hex;
    for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
      m.bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
    }
    out.push_back(std::move(m));
  }
  return out;
}

TEST(Ros1RealData, ArdroneImuDecodesExactly) {
  const auto samples = load_samples();
  ASSERT_EQ(samples.size(), 6u);
  uint32_t expected_seq = 0;
  for (const RawMessage& raw : samples) {
    if (raw.type != "sensor_msgs/Imu") continue;
    EXPECT_EQ(raw.md5, "6a62c6daae103f4ff57a132d6f95cec2");  // interop.md §4
    msg::Imu m;
    uint32_t seq = 0;
    const DecodeResult r = decode_ros1(raw.bytes, m, &seq);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(seq, expected_seq++);
    EXPECT_EQ(m.header.frame_id, "base_link");
    EXPECT_EQ(m.header.stamp.sec, 1381518692);  // 2013-10-11, as SOURCE.md says
    const auto& q = m.orientation;
    EXPECT_NEAR(std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w), 1.0, 1e-3);
    const auto& a = m.linear_acceleration;
    const double g = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    EXPECT_GT(g, 7.0);
    EXPECT_LT(g, 12.0);
    EXPECT_EQ(encode_ros1(m, seq), raw.bytes);  // byte-exact
    // Transcoded CDR decodes back to the same message.
    const TranscodeResult t = transcode_ros1_to_cdr(raw.type, raw.bytes);
    ASSERT_TRUE(t.status.ok());
    EXPECT_EQ(t.cdr.size(), 4u + 8 + 4 + 10 + 2 + 296);  // "base_link": 26 -> pad to 32
    msg::Imu back;
    ASSERT_TRUE(decode_cdr(t.cdr, back).ok());
    EXPECT_EQ(back, m);
  }
  EXPECT_EQ(expected_seq, 3u);
}

TEST(Ros1RealData, ArdroneOdometryDecodesExactly) {
  int n = 0;
  for (const RawMessage& raw : load_samples()) {
    if (raw.type != "nav_msgs/Odometry") continue;
    ++n;
    msg::Odometry m;
    uint32_t seq = 0;
    ASSERT_TRUE(decode_ros1(raw.bytes, m, &seq).ok());
    EXPECT_EQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.child_frame_id, "base_link");
    EXPECT_EQ(encode_ros1(m, seq), raw.bytes);
    const TranscodeResult t = transcode_ros1_to_cdr(raw.type, raw.bytes);
    ASSERT_TRUE(t.status.ok());
    EXPECT_EQ(t.cdr.size(), 724u);  // "odom"/"base_link": the interop.md verified size
  }
  EXPECT_EQ(n, 3);
}

TEST(Ros1RealData, EveryTruncationOfRealMessagesIsCaught) {
  for (const RawMessage& raw : load_samples()) {
    for (std::size_t len = 0; len < raw.bytes.size(); len += 7) {
      const TranscodeResult t =
          transcode_ros1_to_cdr(raw.type, std::span<const uint8_t>(raw.bytes.data(), len));
      EXPECT_FALSE(t.status.ok());
      EXPECT_TRUE(t.cdr.empty());
    }
  }
}

}  // namespace
}  // namespace frlio::io::codec
