// convert_bag: typed round trips (Imu, CustomMsg, Odometry) through every storage, ROS 1 to
// ROS 2 transcoding on a real bag, unsupported ROS 1 types skipped and counted.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/codec/ros1.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/odometry.hpp"
#include "io/rosbag2/bag_convert.hpp"
#include "io/rosbag2/ros1_reader.hpp"
#include "temp_dir.hpp"

namespace frlio::io::rosbag2 {
namespace {

namespace fs = std::filesystem;

msg::Imu make_imu(int i) {
  msg::Imu m;
  m.header.stamp = msg::Time::from_ns(1'000'000'000 + i * 5'000'000);
  m.header.frame_id = "livox_frame";
  m.angular_velocity = {0.01 * i, -0.02, 0.5};
  m.linear_acceleration = {0.1, 0.2, 1.0 + 0.001 * i};  // g, as the Livox driver sends
  m.orientation_covariance[0] = -1;
  return m;
}

msg::CustomMsg make_scan(int i) {
  msg::CustomMsg m;
  m.header.stamp = msg::Time::from_ns(1'000'000'000 + i * 100'000'000);
  m.header.frame_id = "livox_frame";
  m.timebase = static_cast<uint64_t>(m.header.stamp.to_ns());
  for (int p = 0; p < 300; ++p) {
    m.points.push_back(msg::CustomPoint{uint32_t(p * 333), 1.0f + p, -2.0f, 0.5f * i, uint8_t(p),
                                        uint8_t(0x10), uint8_t(p % 4)});
  }
  m.point_num = static_cast<uint32_t>(m.points.size());
  m.lidar_id = 1;
  return m;
}

msg::Odometry make_odom(int i) {
  msg::Odometry m;
  m.header.stamp = msg::Time::from_ns(1'000'000'000 + i * 20'000'000);
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position = {1.0 * i, 2.0, 3.0};
  m.pose.covariance[35] = 0.25;
  m.twist.twist.linear = {0.5, 0, 0};
  return m;
}

template <typename T>
void expect_decodes_to(const BagMessageView& m, const T& expected) {
  T decoded;
  const codec::DecodeResult r = codec::decode_cdr(m.data, decoded);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(decoded, expected) << m.topic->name << " @" << m.log_time_ns;
}

void check_typed_bag(const std::string& path) {
  auto r = open_bag(path);
  ASSERT_EQ(r->topics().size(), 3u);
  for (const TopicInfo& t : r->topics()) {
    EXPECT_EQ(t.serialization_format, "cdr");
    EXPECT_FALSE(r->message_definition(t.type).empty() && r->format() == BagFormat::kMcap)
        << t.type;
  }
  int imu = 0, scan = 0, odom = 0;
  BagMessageView m;
  while (r->next(m)) {
    if (m.topic->type == "sensor_msgs/msg/Imu") expect_decodes_to(m, make_imu(imu++));
    if (m.topic->type == "livox_ros_driver2/msg/CustomMsg") expect_decodes_to(m, make_scan(scan++));
    if (m.topic->type == "nav_msgs/msg/Odometry") expect_decodes_to(m, make_odom(odom++));
  }
  EXPECT_EQ(imu, 200);
  EXPECT_EQ(scan, 10);
  EXPECT_EQ(odom, 50);
  EXPECT_TRUE(r->issues().empty());
}

TEST(ConvertBag, TypedRoundTripThroughEveryStorage) {
  test::TempDir tmp;
  {
    BagWriteOptions o;
    o.format = BagFormat::kSqlite3;
    o.distro = RosDistro::kHumble;
    auto w = create_bag(tmp / "a", o);
    for (const char* type :
         {"sensor_msgs/msg/Imu", "livox_ros_driver2/msg/CustomMsg", "nav_msgs/msg/Odometry"}) {
      const std::string topic = std::string("/") + (type[0] == 's'   ? "imu"
                                                    : type[0] == 'l' ? "lidar"
                                                                     : "odom");
      w->add_topic(TopicInfo{topic, type, "cdr", "", "", 0},
                   codec::ros2msg_schema(type).value_or(""));
    }
    for (int i = 0; i < 200; ++i) {
      const msg::Imu imu = make_imu(i);
      w->write("/imu", imu.header.stamp.to_ns(), codec::encode_cdr(imu));
      if (i < 10) {
        const msg::CustomMsg s = make_scan(i);
        w->write("/lidar", s.header.stamp.to_ns(), codec::encode_cdr(s));
      }
      if (i < 50) {
        const msg::Odometry od = make_odom(i);
        w->write("/odom", od.header.stamp.to_ns(), codec::encode_cdr(od));
      }
    }
    w->close();
  }
  check_typed_bag(tmp / "a");
  struct Step {
    const char* from;
    const char* to;
    BagFormat format;
    BagCompression compression;
    RosDistro distro;
  };
  for (const Step& s :
       {Step{"a", "b", BagFormat::kMcap, BagCompression::kZstd, RosDistro::kJazzy},
        Step{"b", "c", BagFormat::kMcap, BagCompression::kLz4, RosDistro::kHumble},
        Step{"c", "d", BagFormat::kMcap, BagCompression::kNone, RosDistro::kJazzy},
        Step{"d", "e", BagFormat::kSqlite3, BagCompression::kNone, RosDistro::kJazzy},
        Step{"e", "f", BagFormat::kSqlite3, BagCompression::kNone, RosDistro::kHumble}}) {
    ConvertOptions o;
    o.write.format = s.format;
    o.write.compression = s.compression;
    o.write.distro = s.distro;
    const ConvertReport report = convert_bag(tmp / s.from, tmp / s.to, o);
    EXPECT_EQ(report.messages_written, 260u) << s.to;
    check_typed_bag(tmp / s.to);
  }
  // Jazzy db3 "e" carries the definitions from the MCAP schemas.
  auto e = open_bag(tmp / "e");
  EXPECT_EQ(e->message_definition("nav_msgs/msg/Odometry"),
            codec::ros2msg_schema("nav_msgs/msg/Odometry").value());
  // Topic selection.
  ConvertOptions only;
  only.topics = {"/odom", "/nope"};
  const ConvertReport report = convert_bag(tmp / "a", tmp / "g", only);
  EXPECT_EQ(report.messages_written, 50u);
  EXPECT_EQ(report.missing_topics, std::vector<std::string>{"/nope"});
  EXPECT_EQ(open_bag(tmp / "g")->topics().size(), 1u);
}

TEST(ConvertBag, Ros1ImuTranscodedToCdrMatchesTheRos1Decode) {
  const std::string path =
      std::string(FRLIO_SHARED_DATA_DIR) + "/robot_localization/test3_ardrone_2014-10-02.bag";
  if (!Ros1Reader::available() || !fs::exists(path)) GTEST_SKIP() << "ROS 1 bag unavailable";
  test::TempDir tmp;
  ConvertOptions o;
  o.topics = {"/ardrone/imu"};
  o.write.format = BagFormat::kSqlite3;
  const ConvertReport report = convert_bag(path, tmp / "out", o);
  EXPECT_EQ(report.messages_written, 25217u);
  EXPECT_TRUE(report.skipped_unsupported.empty());
  EXPECT_TRUE(report.transcode_failures.empty());
  auto in = open_bag(path);
  in->set_topic_filter({"/ardrone/imu"});
  auto out = open_bag(tmp / "out");
  ASSERT_EQ(out->topics().size(), 1u);
  EXPECT_EQ(out->topics()[0].type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(out->message_definition("sensor_msgs/msg/Imu"),
            codec::ros2msg_schema("sensor_msgs/msg/Imu").value());
  BagMessageView a, b;
  for (int i = 0; i < 500; ++i) {
    ASSERT_TRUE(in->next(a));
    ASSERT_TRUE(out->next(b));
    EXPECT_EQ(a.log_time_ns, b.log_time_ns);
    msg::Imu from_ros1, from_cdr;
    ASSERT_TRUE(codec::decode_ros1(a.data, from_ros1).ok());
    ASSERT_TRUE(codec::decode_cdr(b.data, from_cdr).ok());
    ASSERT_EQ(from_ros1, from_cdr);
  }
}

TEST(ConvertBag, UnsupportedRos1TypesAreSkippedAndCounted) {
  const std::string path = std::string(FRLIO_SHARED_DATA_DIR) + "/ouster-sdk/bag/512x10_raw.bag";
  if (!Ros1Reader::available() || !fs::exists(path)) GTEST_SKIP() << "ROS 1 bag unavailable";
  test::TempDir tmp;
  const ConvertReport report = convert_bag(path, tmp / "out", ConvertOptions{});
  EXPECT_EQ(report.messages_read, 43u);
  EXPECT_EQ(report.messages_written, 0u);
  EXPECT_EQ(report.skipped_unsupported.at("/os_node0/lidar_packets (ouster_ros/PacketMsg)"), 32u);
  EXPECT_EQ(report.skipped_unsupported.at("/os_node0/imu_packets (ouster_ros/PacketMsg)"), 10u);
  EXPECT_EQ(report.skipped_unsupported.size(), 3u);
}

TEST(ConvertBag, BadInputOrOutputIsBagError) {
  test::TempDir tmp;
  EXPECT_THROW(convert_bag(tmp / "missing", tmp / "out", ConvertOptions{}), BagError);
}

}  // namespace
}  // namespace frlio::io::rosbag2
