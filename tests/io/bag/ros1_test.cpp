// ROS 1 bags through librosbag: the real robot_localization and ouster-sdk bags (bz2 and
// uncompressed chunks), decoded with the io-codec ROS 1 decoder; truncated and corrupt files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/bag/bag_reader.hpp"
#include "io/codec/ros1.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/odometry.hpp"
#include "io/rosbag2/ros1_reader.hpp"
#include "temp_dir.hpp"

namespace frlio::io::rosbag2 {
namespace {

namespace fs = std::filesystem;

std::string real(const std::string& rel) {
  return std::string(FRLIO_SHARED_DATA_DIR) + "/" + rel;
}

#define REQUIRE_ROS1_BAG(path)                                         \
  if (!Ros1Reader::available()) GTEST_SKIP() << "built without ROS 1"; \
  if (!fs::exists(path)) GTEST_SKIP() << "shared data absent: " << (path)

const TopicInfo* find_topic(const BagReader& r, const std::string& name) {
  for (const TopicInfo& t : r.topics()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

TEST(Ros1Bag, ArdroneQuadrotorImuAndOdometry) {
  const std::string path = real("robot_localization/test3_ardrone_2014-10-02.bag");
  REQUIRE_ROS1_BAG(path);
  auto r = open_bag(path);
  EXPECT_EQ(r->format(), BagFormat::kRos1);
  ASSERT_EQ(r->topics().size(), 2u);
  const TopicInfo* imu = find_topic(*r, "/ardrone/imu");
  const TopicInfo* odom = find_topic(*r, "/ardrone/odometry/raw");
  ASSERT_NE(imu, nullptr);
  ASSERT_NE(odom, nullptr);
  EXPECT_EQ(imu->type, "sensor_msgs/Imu");
  EXPECT_EQ(imu->serialization_format, "ros1");
  EXPECT_EQ(imu->message_count, 25217u);  // SOURCE.md (python3-rosbag)
  EXPECT_EQ(odom->type, "nav_msgs/Odometry");
  EXPECT_EQ(odom->message_count, 25217u);
  const double duration_s = (r->end_time_ns() - r->start_time_ns()) * 1e-9;
  EXPECT_NEAR(duration_s, 137.8, 0.1);
  EXPECT_NE(r->message_definition("sensor_msgs/Imu").find("geometry_msgs/Quaternion orientation"),
            std::string::npos);

  r->set_topic_filter({"/ardrone/imu"});
  BagMessageView m;
  int64_t last = INT64_MIN;
  uint64_t n = 0;
  double acc_sum = 0;
  int64_t first_stamp = 0, last_stamp = 0;
  std::vector<int64_t> dts;
  while (r->next(m)) {
    ASSERT_EQ(m.topic->name, "/ardrone/imu");
    ASSERT_GE(m.log_time_ns, last);
    last = m.log_time_ns;
    msg::Imu decoded;
    const codec::DecodeResult d = codec::decode_ros1(m.data, decoded);
    ASSERT_TRUE(d.ok()) << d.message();
    if (n == 0) {
      EXPECT_EQ(decoded.header.frame_id, "base_link");
      EXPECT_EQ(m.data.size(), 4u + 4 + 4 + 4 + 9 + 4 * 8 + 3 * 9 * 8 + 2 * 3 * 8);  // 329 bytes
      first_stamp = decoded.header.stamp.to_ns();
    }
    if (n > 0) dts.push_back(decoded.header.stamp.to_ns() - last_stamp);
    last_stamp = decoded.header.stamp.to_ns();
    const auto& a = decoded.linear_acceleration;
    acc_sum += std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    const auto& q = decoded.orientation;
    ASSERT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-3);
    ++n;
  }
  EXPECT_EQ(n, 25217u);
  EXPECT_NEAR(acc_sum / double(n), 9.55, 0.05);  // SOURCE.md: |a| mean 9.55 m/s²
  // SOURCE.md: ~208 Hz from the median dt of 4.8 ms; the mean rate is lower (gaps):
  // 25216 intervals over 137.8 s = 183 Hz.
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  EXPECT_NEAR(1e9 / double(dts[dts.size() / 2]), 208, 5);
  EXPECT_NEAR(double(n - 1) / ((last_stamp - first_stamp) * 1e-9), 183.0, 1.0);
  EXPECT_TRUE(r->issues().empty());
}

TEST(Ros1Bag, XsensAndHuskyTopicCounts) {
  const std::string xsens = real("robot_localization/test1_xsens_stereo_2014.bag");
  const std::string husky = real("robot_localization/test1_husky_gps_2018.bag");
  REQUIRE_ROS1_BAG(xsens);
  auto r = open_bag(xsens);
  ASSERT_NE(find_topic(*r, "/xsens/imu_data"), nullptr);
  EXPECT_EQ(find_topic(*r, "/xsens/imu_data")->message_count, 13334u);
  EXPECT_EQ(find_topic(*r, "/my_odometry2imu/imu_data")->message_count, 13333u);
  EXPECT_EQ(find_topic(*r, "/stereo_odometer/odometry")->message_count, 1313u);
  EXPECT_EQ(find_topic(*r, "/wheel_odometry")->message_count, 1294u);
  REQUIRE_ROS1_BAG(husky);
  r = open_bag(husky);
  ASSERT_NE(find_topic(*r, "/fix"), nullptr);
  EXPECT_EQ(find_topic(*r, "/fix")->type, "sensor_msgs/NavSatFix");
  EXPECT_EQ(find_topic(*r, "/fix")->message_count, 989u);
  EXPECT_EQ(find_topic(*r, "/imu/data")->message_count, 11865u);
  EXPECT_EQ(find_topic(*r, "/husky_velocity_controller/odom")->message_count, 3952u);
  EXPECT_NEAR((r->end_time_ns() - r->start_time_ns()) * 1e-9, 395.3, 0.1);
  // Odometry decodes through the codec.
  r->set_topic_filter({"/husky_velocity_controller/odom"});
  BagMessageView m;
  ASSERT_TRUE(r->next(m));
  msg::Odometry odom;
  EXPECT_TRUE(codec::decode_ros1(m.data, odom).ok());
}

TEST(Ros1Bag, OusterRawPacketBag) {
  const std::string path = real("ouster-sdk/bag/512x10_raw.bag");
  REQUIRE_ROS1_BAG(path);
  auto r = open_bag(path);
  ASSERT_EQ(r->topics().size(), 3u);
  EXPECT_EQ(find_topic(*r, "/os_node0/lidar_packets")->type, "ouster_ros/PacketMsg");
  EXPECT_EQ(find_topic(*r, "/os_node0/lidar_packets")->message_count, 32u);
  EXPECT_EQ(find_topic(*r, "/os_node0/imu_packets")->message_count, 10u);
  EXPECT_EQ(find_topic(*r, "/os_node0/metadata")->type, "std_msgs/String");
  EXPECT_NEAR((r->end_time_ns() - r->start_time_ns()) * 1e-9, 0.097, 0.002);
  r->set_topic_filter({"/os_node0/imu_packets"});
  BagMessageView m;
  int n = 0;
  while (r->next(m)) {
    // PacketMsg: uint8[] buf = u32 count + 48-byte legacy IMU packet.
    ASSERT_EQ(m.data.size(), 52u);
    EXPECT_EQ(m.data[0] | (m.data[1] << 8), 48);
    ++n;
  }
  EXPECT_EQ(n, 10);
}

TEST(Ros1Bag, SeekAndFilter) {
  const std::string path = real("robot_localization/test3_ardrone_2014-10-02.bag");
  REQUIRE_ROS1_BAG(path);
  auto r = open_bag(path);
  const int64_t mid = r->start_time_ns() + 100'000'000'000;
  // Oracle: a full pass.
  BagMessageView m;
  int64_t expected_first = INT64_MAX;
  uint64_t expected_after = 0;
  while (r->next(m)) {
    if (m.log_time_ns >= mid) {
      expected_first = std::min(expected_first, m.log_time_ns);
      ++expected_after;
    }
  }
  ASSERT_GT(expected_after, 0u);
  r->seek(mid);
  ASSERT_TRUE(r->next(m));
  EXPECT_EQ(m.log_time_ns, expected_first);
  uint64_t after = 1;
  while (r->next(m)) ++after;
  EXPECT_EQ(after, expected_after);
  r->set_topic_filter({"/ardrone/odometry/raw"});
  uint64_t n = 0;
  while (r->next(m)) {
    ASSERT_EQ(m.topic->name, "/ardrone/odometry/raw");
    ++n;
  }
  EXPECT_EQ(n, 25217u);
}

TEST(Ros1Bag, TruncatedAndCorruptFilesGiveErrorsNotCrashes) {
  const std::string path = real("robot_localization/test3_ardrone_2014-10-02.bag");
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  const auto size = fs::file_size(path);
  for (const uintmax_t cut : {uintmax_t{5}, uintmax_t{13}, uintmax_t{100}, uintmax_t{4200},
                              size / 3, size / 2, size - 1000, size - 1}) {
    const std::string f = tmp / ("cut_" + std::to_string(cut) + ".bag");
    fs::copy_file(path, f);
    fs::resize_file(f, cut);
    try {
      auto r = open_bag(f);
      BagMessageView m;
      uint64_t n = 0;
      while (r->next(m)) ++n;
      // librosbag needs the index at the end: a cut file is read by the linear scan (its prefix,
      // with issues) or, when nothing is readable, fails at open.
      EXPECT_TRUE(n < 50434u || !r->issues().empty()) << cut;
    } catch (const BagError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
  // Garbage after a valid magic line, and random bytes in the middle of chunks.
  const std::string garbage = tmp / "garbage.bag";
  {
    std::ofstream out(garbage, std::ios::binary);
    out << "#ROSBAG V2.0\n";
    for (int i = 0; i < 5000; ++i) out.put(static_cast<char>((i * 7919) & 0xFF));
  }
  EXPECT_THROW(open_bag(garbage), BagError);
  const std::string flipped = tmp / "flipped.bag";
  fs::copy_file(path, flipped);
  {
    std::fstream io(flipped, std::ios::binary | std::ios::in | std::ios::out);
    for (uintmax_t off = 20000; off < size - 20000; off += size / 7) {
      io.seekp(static_cast<std::streamoff>(off));
      io.write("\xff\xff\xff\xff\x00\x13", 6);
    }
  }
  try {
    auto r = open_bag(flipped);
    BagMessageView m;
    while (r->next(m)) {
    }
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find(flipped), std::string::npos);
  }
}

TEST(Ros1Bag, HeaderFieldLongerThanItsHeaderIsRefusedBeforeLibrosbag) {
  if (!Ros1Reader::available()) GTEST_SKIP() << "built without ROS 1";
  // The shape fuzz_io_bag_open found: a file header record whose second field claims more bytes
  // than the header holds (librosbag's ros::Header::parse would read past its buffer).
  std::string bytes = "#ROSBAG V2.0\n";
  auto put_u32 = [&bytes](uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  put_u32(4 + 4 + 4 + 6);  // header length
  put_u32(4);
  bytes += std::string("op=\x03", 4);
  put_u32(0x12);  // claims 18 bytes, 6 remain in the header
  bytes += "index_";
  put_u32(0);  // data length
  test::TempDir tmp;
  const std::string path = tmp / "crafted.bag";
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    open_bag(path);
    FAIL() << "expected BagError";
  } catch (const BagError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("header field at byte 25 claims 18 bytes beyond its header"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace frlio::io::rosbag2
