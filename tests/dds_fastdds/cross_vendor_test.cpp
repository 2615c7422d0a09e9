// Cross-vendor interop on loopback: eProsima Fast DDS (the default ROS 2 middleware) against
// frlio::dds on Cyclone DDS, with the ROS 2 topic and type names. The Fast DDS side serializes with
// Fast CDR (fastcdr_ros2_types.hpp), independently of fr-lio's codec. `frlio` commands run as
// child processes, exactly as a user runs them.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "../dds/test_domain.hpp"
#include "child_process.hpp"
#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"
#include "fastcdr_ros2_types.hpp"
#include "fastdds_loopback.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"

namespace frlio::fastdds_test {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
namespace fdds = eprosima::fastdds::dds;

constexpr char kImuDdsType[] = "sensor_msgs::msg::dds_::Imu_";
constexpr char kOdomDdsType[] = "nav_msgs::msg::dds_::Odometry_";
/// Fast DDS needs ~1 s to discover a Cyclone peer (interop.md §2); generous for a loaded box.
constexpr auto kMatchTimeout = 15s;

io::msg::Imu make_imu(int i) {
  io::msg::Imu m;
  m.header.stamp = {1700000100 + i / 200, static_cast<uint32_t>(i % 200) * 5'000'000u};
  m.header.frame_id = "livox_frame";
  m.orientation = {0.01 * i, -0.02, std::sin(0.1 * i), std::cos(0.1 * i)};
  for (int k = 0; k < 9; ++k) {
    m.orientation_covariance[k] = 1e-4 * (k + 1);
    m.angular_velocity_covariance[k] = 2e-4 * (k + 1);
    m.linear_acceleration_covariance[k] = 3e-4 * (k + 1);
  }
  m.angular_velocity = {0.01 * i, -0.02, 0.03 + i};
  m.linear_acceleration = {0.1, -0.2 * i, 9.81};
  return m;
}

io::msg::Odometry make_odom(int i) {
  io::msg::Odometry m;
  m.header.stamp = {1700000000, static_cast<uint32_t>(i) * 5'000'000u};
  m.header.frame_id = "odom";
  m.child_frame_id = "body";
  m.pose.pose.position = {1.5 * i, -2.25, 3.125};
  m.pose.pose.orientation = {0.0, 0.0, std::sin(0.05 * i), std::cos(0.05 * i)};
  for (int k = 0; k < 36; ++k) {
    m.pose.covariance[k] = 0.001 * k;
    m.twist.covariance[k] = -0.5 * k;
  }
  m.twist.twist.linear = {0.5, 0.25 * i, -0.1};
  m.twist.twist.angular = {0.01, -0.02, 0.03 * i};
  return m;
}

fdds::TypeSupport imu_type() {
  return fdds::TypeSupport(new RosTopicType<io::msg::Imu>(kImuDdsType));
}
fdds::TypeSupport odom_type() {
  return fdds::TypeSupport(new RosTopicType<io::msg::Odometry>(kOdomDdsType));
}

/// Takes from a Fast DDS reader into `out` until it holds `n` samples or `timeout` passed.
template <class T>
void take_fastdds(fdds::DataReader* reader, std::vector<T>& out, std::size_t n,
                  std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < n) {
    T m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(m);
      m = T{};
    }
    if (out.size() >= n || std::chrono::steady_clock::now() >= deadline) break;
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20'000'000));
  }
}

std::string scratch_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("frlio_fastdds_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(CrossVendor, FastDdsReadsOdometryFromFrlioPublisher) {
  const dds::ParticipantOptions opts = dds::test::loopback_options();
  dds::Participant cyclone(opts);
  LoopbackParticipant fast(opts.domain_id);
  fdds::DataReader* reader =
      fast.reader(fast.topic("rt/odom", odom_type()), ros_default_reader_qos());
  dds::Publisher pub(cyclone, "/odom", "nav_msgs/msg/Odometry");
  const dds::MatchResult match = pub.wait_for_subscribers(kMatchTimeout);
  ASSERT_TRUE(match.ok) << match.message;
  ASSERT_TRUE(wait_for_writer(reader, kMatchTimeout));

  // 200 Hz, taken as it arrives: the reader keeps the last 10 (ROS default depth) only.
  constexpr int kCount = 40;
  std::vector<io::msg::Odometry> got;
  for (int i = 0; i < kCount; ++i) {
    ASSERT_TRUE(pub.publish(make_odom(i)).ok);
    take_fastdds(reader, got, kCount, 5ms);
  }
  take_fastdds(reader, got, kCount, 10s);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) {
    SCOPED_TRACE(i);
    const io::msg::Odometry& m = got[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.header.stamp.sec, 1700000000);
    EXPECT_EQ(m.header.stamp.nanosec, static_cast<uint32_t>(i) * 5'000'000u);
    EXPECT_EQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.child_frame_id, "body");
    EXPECT_DOUBLE_EQ(m.pose.pose.position.x, 1.5 * i);
    EXPECT_DOUBLE_EQ(m.twist.twist.angular.z, 0.03 * i);
    EXPECT_EQ(m, make_odom(i));  // every other field, bit for bit
  }
}

TEST(CrossVendor, FastDdsReadsImuPlayedByFrlioPlay) {
  const std::string dir = scratch_dir("play");
  constexpr int kCount = 40;
  {
    std::unique_ptr<io::BagWriter> bag = io::create_bag(dir + "/bag", {});
    io::TopicInfo topic;
    topic.name = "/livox/imu";
    topic.type = "sensor_msgs/msg/Imu";
    bag->add_topic(topic, io::codec::ros2msg_schema("sensor_msgs/msg/Imu").value());
    for (int i = 0; i < kCount; ++i) {
      bag->write("/livox/imu", make_imu(i).header.stamp.to_ns(),
                 io::codec::encode_cdr(make_imu(i)));
    }
    bag->close();
  }
  const dds::ParticipantOptions opts = dds::test::loopback_options();
  LoopbackParticipant fast(opts.domain_id);
  fdds::DataReader* reader =
      fast.reader(fast.topic("rt/livox/imu", imu_type()), ros_default_reader_qos());

  ChildProcess play({FRLIO_BINARY, "play", dir + "/bag", "--localhost", "--domain",
                     std::to_string(opts.domain_id), "--wait-for-subscribers", "20"},
                    dir + "/play.out", dir + "/play.err");
  std::vector<io::msg::Imu> got;
  take_fastdds(reader, got, kCount, 30s);
  const int rc = play.wait(30s);
  ASSERT_EQ(rc, 0) << play.out() << play.err();
  EXPECT_THAT(play.out(), HasSubstr("published 40 messages"));
  EXPECT_THAT(play.err(), Not(HasSubstr("warning"))) << "play did not see the Fast DDS reader";
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) {
    SCOPED_TRACE(i);
    const io::msg::Imu& m = got[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.header.stamp, make_imu(i).header.stamp);
    EXPECT_EQ(m.header.frame_id, "livox_frame");
    EXPECT_DOUBLE_EQ(m.angular_velocity.z, 0.03 + i);
    EXPECT_DOUBLE_EQ(m.linear_acceleration.y, -0.2 * i);
    EXPECT_EQ(m, make_imu(i));
  }
  std::filesystem::remove_all(dir);
}

TEST(CrossVendor, FrlioSubscriberReadsImuFromFastDds) {
  const dds::ParticipantOptions opts = dds::test::loopback_options();
  dds::Participant cyclone(opts);
  dds::Subscriber sub(cyclone, "/livox/imu", "sensor_msgs/msg/Imu");
  LoopbackParticipant fast(opts.domain_id);
  fdds::DataWriter* writer =
      fast.writer(fast.topic("rt/livox/imu", imu_type()), ros_default_writer_qos());
  ASSERT_TRUE(wait_for_reader(writer, kMatchTimeout));
  const dds::MatchResult match = sub.wait_for_publishers(kMatchTimeout);
  ASSERT_TRUE(match.ok) << match.message;

  // 200 Hz, taken as it arrives: the reader keeps the last 10 (ROS default depth) only.
  constexpr std::size_t kCount = 40;
  std::vector<io::msg::Imu> got;
  for (std::size_t i = 0; i < kCount; ++i) {
    io::msg::Imu m = make_imu(static_cast<int>(i));
    ASSERT_TRUE(writer->write(&m));
    sub.wait(5ms);
    sub.take(got);
  }
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (got.size() < kCount && std::chrono::steady_clock::now() < deadline) {
    sub.wait(50ms);
    sub.take(got);
  }
  ASSERT_EQ(got.size(), kCount) << sub.stats().last_reject;
  for (std::size_t i = 0; i < kCount; ++i) EXPECT_EQ(got[i], make_imu(static_cast<int>(i))) << i;
  EXPECT_EQ(sub.stats().rejected(), 0u);
}

TEST(CrossVendor, BestEffortFastDdsWriterIsReportedToReliableSubscriber) {
  const dds::ParticipantOptions opts = dds::test::loopback_options();
  dds::Participant cyclone(opts);
  dds::Subscriber sub(cyclone, "/livox/imu", "sensor_msgs/msg/Imu", dds::ros_default_qos());
  LoopbackParticipant fast(opts.domain_id);
  fdds::DataWriterQos qos = ros_default_writer_qos();
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // the sensor-data profile
  fast.writer(fast.topic("rt/livox/imu", imu_type()), qos);
  const dds::MatchResult r = sub.wait_for_publishers(kMatchTimeout);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, StartsWith("QoS mismatch on /livox/imu: reliability")) << r.message;
  EXPECT_EQ(sub.status().matched, 0);
}

TEST(CrossVendor, TopicListShowsFastDdsTopicsWithRosTypes) {
  const dds::ParticipantOptions opts = dds::test::loopback_options();
  LoopbackParticipant fast(opts.domain_id);
  fast.writer(fast.topic("rt/livox/imu", imu_type()), ros_default_writer_qos());
  fast.writer(fast.topic("rt/odom", odom_type()), ros_default_writer_qos());
  const std::string dir = scratch_dir("list");
  ChildProcess list({FRLIO_BINARY, "topic", "list", "-t", "--localhost", "--domain",
                     std::to_string(opts.domain_id), "--wait", "3"},
                    dir + "/list.out", dir + "/list.err");
  ASSERT_EQ(list.wait(30s), 0) << list.err();
  EXPECT_THAT(list.out(), HasSubstr("/livox/imu [sensor_msgs/msg/Imu]"));
  EXPECT_THAT(list.out(), HasSubstr("/odom [nav_msgs/msg/Odometry]"));
  std::filesystem::remove_all(dir);
}

TEST(CrossVendor, TopicEchoReportsAnIncompatibleWriter) {
  // echo/hz adapt reliability and durability to the writer they discover, so only a policy they
  // cannot adapt to can mismatch: an EXCLUSIVE-ownership writer never matches a SHARED reader.
  // `frlio topic echo` must say so (topic and policy) and fail instead of waiting silently.
  // (Fast DDS 2.9 does not announce an XCDR2 data representation in discovery, so that case is
  // covered Cyclone-to-Cyclone in tests/dds.)
  const dds::ParticipantOptions opts = dds::test::loopback_options();
  LoopbackParticipant fast(opts.domain_id);
  fdds::DataWriterQos qos = ros_default_writer_qos();
  qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  fast.writer(fast.topic("rt/livox/imu", imu_type()), qos);
  const std::string dir = scratch_dir("echo");
  ChildProcess echo({FRLIO_BINARY, "topic", "echo", "/livox/imu", "--localhost", "--domain",
                     std::to_string(opts.domain_id), "--count", "1", "--discover-timeout", "15",
                     "--timeout", "2"},
                    dir + "/echo.out", dir + "/echo.err");
  EXPECT_EQ(echo.wait(40s), 1);
  EXPECT_THAT(echo.err(), HasSubstr("frlio: QoS mismatch on /livox/imu: ownership"))
      << echo.out() << echo.err();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace frlio::fastdds_test
