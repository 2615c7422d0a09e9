// Publish -> subscribe on loopback: byte-identical CDR, QoS mismatch reporting, malformed samples,
// publisher restart, and a second process on the real loopback wire.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"
#include "io/codec/cdr.hpp"
#include "test_domain.hpp"

namespace frlio::dds {
namespace {

using namespace std::chrono_literals;

io::msg::Imu make_imu(int i) {
  io::msg::Imu m;
  m.header.stamp = {100 + i, 250'000'000u};
  m.header.frame_id = "livox_frame";
  m.orientation = {0.0, 0.0, std::sin(0.1 * i), std::cos(0.1 * i)};
  m.orientation_covariance[0] = -1.0;
  m.angular_velocity = {0.01 * i, -0.02, 0.03};
  m.linear_acceleration = {0.1, 0.2, 9.81 + i};
  return m;
}

io::msg::Odometry make_odom(int i) {
  io::msg::Odometry m;
  m.header.stamp = {1700000000, static_cast<uint32_t>(i) * 5'000'000u};
  m.header.frame_id = "map";
  m.child_frame_id = "base_link";
  m.pose.pose.position = {1.0 * i, -2.0, 3.5};
  m.pose.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  for (int k = 0; k < 36; ++k) m.pose.covariance[k] = 0.001 * k;
  m.twist.twist.linear = {0.5, 0.0, -0.1};
  m.twist.covariance[35] = 42.0;
  return m;
}

/// Takes until `n` samples arrived or `timeout` passed.
template <class T>
std::vector<T> take_n(Subscriber& sub, std::size_t n, std::chrono::milliseconds timeout) {
  std::vector<T> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    sub.wait(20ms);
    sub.take(out);
  }
  return out;
}

/// Received bytes equal what our encoder wrote, except that Cyclone pads the payload to a multiple
/// of 4 and records the pad count in the encapsulation options (XTypes 7.6.3.1.2), as every RMW
/// on Cyclone does. Our decoder accepts up to 3 such bytes.
void expect_same_cdr(const std::vector<uint8_t>& got, const std::vector<uint8_t>& sent) {
  const std::size_t pad = (4 - sent.size() % 4) % 4;
  ASSERT_EQ(got.size(), sent.size() + pad);
  EXPECT_EQ(got[0], 0x00);
  EXPECT_EQ(got[1], 0x01);
  EXPECT_EQ(got[2], 0x00);
  EXPECT_EQ(got[3], pad);
  EXPECT_TRUE(std::equal(sent.begin() + 4, sent.end(), got.begin() + 4));
  for (std::size_t i = sent.size(); i < got.size(); ++i) EXPECT_EQ(got[i], 0) << i;
}

template <class T>
void expect_round_trip(const std::string& topic, const T& m) {
  Participant p(test::loopback_options());
  Subscriber sub(p, topic, io::codec::ros2_type_name<T>());
  Publisher pub(p, topic, io::codec::ros2_type_name<T>());
  const MatchResult match = pub.wait_for_subscribers(2s);
  ASSERT_TRUE(match.ok) << match.message;
  ASSERT_TRUE(pub.publish(m).ok);
  std::vector<ReceivedSample> got;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (got.empty() && std::chrono::steady_clock::now() < deadline) {
    sub.wait(50ms);
    sub.take_cdr(got);
  }
  ASSERT_EQ(got.size(), 1u);
  expect_same_cdr(got[0].cdr, io::codec::encode_cdr(m));
  EXPECT_GT(got[0].source_time_ns, 0);
  T decoded;
  ASSERT_TRUE(decode_and_check(got[0].cdr, decoded).ok());
  EXPECT_EQ(decoded, m);
}

TEST(DdsPubSub, ImuRoundTripIsByteIdentical) {
  expect_round_trip("/livox/imu", make_imu(3));
}

TEST(DdsPubSub, OdometryRoundTripIsByteIdentical) {
  expect_round_trip("/odom", make_odom(7));
}

TEST(DdsPubSub, VehicleOdometryRoundTripIsByteIdentical) {
  io::msg::VehicleOdometry v;
  v.timestamp = 123456789;
  v.pose_frame = io::msg::VehicleOdometry::kPoseFrameFrd;
  v.position = {1, 2, -3};
  v.q = {1, 0, 0, 0};
  v.quality = -1;
  expect_round_trip("/fmu/in/vehicle_visual_odometry", v);
}

TEST(DdsPubSub, TypedTakeDecodesEveryField) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/odom", "nav_msgs/msg/Odometry");
  Publisher pub(p, "/odom", "nav_msgs/msg/Odometry");
  ASSERT_TRUE(pub.wait_for_subscribers(2s).ok);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(pub.publish(make_odom(i)).ok);
  const auto got = take_n<io::msg::Odometry>(sub, 5, 2s);
  ASSERT_EQ(got.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], make_odom(i));
  EXPECT_EQ(sub.stats().accepted, 5u);
  EXPECT_EQ(sub.stats().rejected(), 0u);
  EXPECT_THROW(sub.take(*std::make_unique<std::vector<io::msg::Imu>>()), DdsError);
  EXPECT_THROW(pub.publish(make_imu(0)), DdsError);
}

TEST(DdsPubSub, NoSubscriberIsReportedByName) {
  Participant p(test::loopback_options());
  Publisher pub(p, "/odom", "nav_msgs/msg/Odometry");
  const MatchResult r = pub.wait_for_subscribers(200ms);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no subscriber matched /odom within 200 ms");
}

TEST(DdsPubSub, QosMismatchIsReportedNotSilent) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/x", "sensor_msgs/msg/Imu", ros_default_qos());  // reliable reader
  Publisher pub(p, "/x", "sensor_msgs/msg/Imu", sensor_data_qos());   // best-effort writer
  const MatchResult w = pub.wait_for_subscribers(1s);
  EXPECT_FALSE(w.ok);
  EXPECT_EQ(w.message.rfind("QoS mismatch on /x: reliability", 0), 0u) << w.message;
  const MatchResult r = sub.wait_for_publishers(1s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message.rfind("QoS mismatch on /x: reliability", 0), 0u) << r.message;
  EXPECT_EQ(sub.status().matched, 0);
}

TEST(DdsPubSub, BestEffortReaderMatchesReliableWriter) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/livox/imu", "sensor_msgs/msg/Imu", sensor_data_qos());
  Publisher pub(p, "/livox/imu", "sensor_msgs/msg/Imu", ros_default_qos());
  const MatchResult w = pub.wait_for_subscribers(2s);
  EXPECT_TRUE(w.ok) << w.message;
}

TEST(DdsPubSub, MalformedSamplesAreRejectedAndCounted) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/livox/lidar", "livox_ros_driver2/msg/CustomMsg");
  Publisher pub(p, "/livox/lidar", "livox_ros_driver2/msg/CustomMsg");
  ASSERT_TRUE(pub.wait_for_subscribers(2s).ok);

  io::msg::CustomMsg good;
  good.header.frame_id = "livox_frame";
  good.points.resize(4);
  good.point_num = 4;
  io::msg::CustomMsg mismatch = good;
  mismatch.point_num = 1000;  // valid CDR, inconsistent fields: crosses the wire, rejected by us
  io::msg::CustomMsg nan_point = good;
  nan_point.points[2].z = std::nanf("");

  // Not valid CDR for the type: rejected before it is sent.
  std::vector<uint8_t> oversized = io::codec::encode_cdr(good);
  const std::size_t seq_len_at = oversized.size() - (3 * 20 + 19) - 4;
  ASSERT_EQ(oversized[seq_len_at], 4);
  oversized[seq_len_at + 3] = 0x40;  // 2^30 + 4 points claimed
  const PublishResult r1 = pub.publish_cdr(oversized);
  EXPECT_FALSE(r1.ok);
  EXPECT_NE(r1.error.find("not a valid livox_ros_driver2/msg/CustomMsg"), std::string::npos);
  const std::vector<uint8_t> garbage{0x00, 0x01, 0x00, 0x00, 0xde, 0xad};
  EXPECT_FALSE(pub.publish_cdr(garbage).ok);
  EXPECT_FALSE(pub.publish_cdr(std::vector<uint8_t>{0x07, 0x07}).ok);
  EXPECT_EQ(pub.rejected(), 3u);

  ASSERT_TRUE(pub.publish(mismatch).ok);
  ASSERT_TRUE(pub.publish(nan_point).ok);
  ASSERT_TRUE(pub.publish(good).ok);
  std::vector<io::msg::CustomMsg> got;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (sub.stats().received < 3 && std::chrono::steady_clock::now() < deadline) {
    sub.wait(20ms);
    sub.take(got);
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], good);
  EXPECT_EQ(sub.stats().received, 3u);
  EXPECT_EQ(sub.stats().rejected_inconsistent, 1u);
  EXPECT_EQ(sub.stats().rejected_non_finite, 1u);
  EXPECT_EQ(sub.stats().last_reject, "/livox/lidar: points[2].z is NaN");
}

TEST(DdsPubSub, SubscriberKeepsReceivingAcrossPublisherRestart) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/odom", "nav_msgs/msg/Odometry");
  std::vector<io::msg::Odometry> got;
  for (int round = 0; round < 2; ++round) {
    Publisher pub(p, "/odom", "nav_msgs/msg/Odometry");
    ASSERT_TRUE(pub.wait_for_subscribers(2s).ok) << "round " << round;
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(pub.publish(make_odom(10 * round + i)).ok);
    const auto part = take_n<io::msg::Odometry>(sub, 5, 2s);
    got.insert(got.end(), part.begin(), part.end());
  }  // writer deleted at the end of each round
  ASSERT_EQ(got.size(), 10u);
  EXPECT_EQ(got[4], make_odom(4));
  EXPECT_EQ(got[5], make_odom(10));
  EXPECT_EQ(got[9], make_odom(14));
}

TEST(DdsPubSub, SecondProcessOverLoopbackWire) {
  // Fork before any DDS entity exists so the child starts its own Cyclone instance: samples then
  // cross the loopback interface (unicast discovery of the localhost config) instead of the
  // in-process path.
  // Discovery is asymmetric: the writer can match the reader before the reader has matched the
  // writer, and a keep-last-10 writer then only retransmits its last 10 samples. So the child
  // starts publishing when the parent's reader has matched too (a byte on a pipe).
  // Reliable keep-last-10 (the ROS default) is not lossless: under load the writer may overwrite
  // a sample the reader has not acknowledged yet, or the reader one not taken yet (a clean-clone
  // run once got 49 of 50). Both histories hold every sample here, so none can be lost.
  const ParticipantOptions opts = test::loopback_options();
  constexpr int kCount = 50;
  const QosProfile lossless{Reliability::kReliable, Durability::kVolatile, kCount};
  int go[2];
  ASSERT_EQ(pipe(go), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(go[1]);
    int rc = 1;
    {
      Participant p(opts);
      Publisher pub(p, "/odom", "nav_msgs/msg/Odometry", lossless);
      char byte = 0;
      if (pub.wait_for_subscribers(10s).ok && read(go[0], &byte, 1) == 1) {
        rc = 0;
        for (int i = 0; i < kCount; ++i) {
          if (!pub.publish(make_odom(i)).ok) rc = 2;
          std::this_thread::sleep_for(5ms);
        }
        std::this_thread::sleep_for(500ms);  // let reliable retransmits finish
      }
    }
    _exit(rc);
  }
  std::vector<io::msg::Odometry> got;
  {
    Participant p(opts);
    Subscriber sub(p, "/odom", "nav_msgs/msg/Odometry", lossless);
    EXPECT_TRUE(sub.wait_for_publishers(10s).ok);
    const char byte = 1;
    // A failed wait still releases the child. The parent's own read end stays open until after
    // the write, so a child that already left cannot make it raise SIGPIPE.
    EXPECT_EQ(write(go[1], &byte, 1), 1);
    close(go[1]);
    close(go[0]);
    got = take_n<io::msg::Odometry>(sub, kCount, 15s);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], make_odom(i));
}

}  // namespace
}  // namespace frlio::dds
