// QoS mismatches and missing peers are reported with the topic and the policy, never silent; and
// discovery shows what a writer offers, so tools can subscribe compatibly.
#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <dds/dds.h>

#include "dds/discovery.hpp"
#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"
#include "ros2_types.h"  // idlc output of src/dds/idl (frlio_dds_idl)
#include "test_domain.hpp"

namespace frlio::dds {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr QosProfile kTransientLocal{Reliability::kReliable, Durability::kTransientLocal, 1};

TEST(DdsQosMismatch, ReliabilityMessageSaysWhatToChange) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/livox/imu", "sensor_msgs/msg/Imu", ros_default_qos());
  Publisher pub(p, "/livox/imu", "sensor_msgs/msg/Imu", sensor_data_qos());
  const MatchResult r = sub.wait_for_publishers(2s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message,
            "QoS mismatch on /livox/imu: reliability (1 incompatible writer(s)); this reader "
            "requests reliable, the writer offers best_effort (subscribe with the sensor-data "
            "profile to accept it)");
  const MatchResult w = pub.wait_for_subscribers(2s);
  EXPECT_THAT(w.message, StartsWith("QoS mismatch on /livox/imu: reliability (1 incompatible "
                                    "reader(s)); this writer offers best_effort"));
}

TEST(DdsQosMismatch, DurabilityMismatchIsReportedOnBothSides) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/map_info", "nav_msgs/msg/Odometry", kTransientLocal);
  Publisher pub(p, "/map_info", "nav_msgs/msg/Odometry", ros_default_qos());  // volatile
  const MatchResult r = sub.wait_for_publishers(2s);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, StartsWith("QoS mismatch on /map_info: durability"));
  EXPECT_THAT(r.message, HasSubstr("this reader requests transient_local"));
  EXPECT_EQ(r.status.matched, 0);
  const MatchResult w = pub.wait_for_subscribers(2s);
  EXPECT_FALSE(w.ok);
  EXPECT_THAT(w.message, StartsWith("QoS mismatch on /map_info: durability"));
  EXPECT_THAT(w.message, HasSubstr("this writer offers volatile"));
}

TEST(DdsQosMismatch, TransientLocalWriterServesVolatileReader) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/map_info", "nav_msgs/msg/Odometry", ros_default_qos());
  Publisher pub(p, "/map_info", "nav_msgs/msg/Odometry", kTransientLocal);
  const MatchResult r = sub.wait_for_publishers(2s);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.status.incompatible_qos_total, 0);
}

TEST(DdsQosMismatch, Xcdr2WriterIsReportedAsDataRepresentationMismatch) {
  // E.g. @appendable types (RTI ros-data-types) need XCDR2, which no ROS 2 reader accepts.
  Participant p(test::loopback_options());
  Subscriber sub(p, "/livox/imu", "sensor_msgs/msg/Imu");
  const dds_entity_t topic = dds_create_topic(p.handle(), &sensor_msgs_msg_dds__Imu__desc,
                                              "rt/livox/imu", nullptr, nullptr);
  ASSERT_GT(topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  const dds_data_representation_id_t xcdr2 = DDS_DATA_REPRESENTATION_XCDR2;
  dds_qset_data_representation(qos, 1, &xcdr2);
  const dds_entity_t writer = dds_create_writer(p.handle(), topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(writer, 0);
  const MatchResult r = sub.wait_for_publishers(2s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message,
            "QoS mismatch on /livox/imu: data_representation (1 incompatible writer(s)); the "
            "writer uses a data representation other than XCDR1 (XCDR2, e.g. @appendable "
            "types); ROS 2 types are @final XCDR1");
  dds_delete(writer);
}

TEST(DdsQosMismatch, MismatchIsNamedEvenWhenAnotherWriterMatched) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/livox/imu", "sensor_msgs/msg/Imu", ros_default_qos());
  Publisher good(p, "/livox/imu", "sensor_msgs/msg/Imu", ros_default_qos());
  Publisher bad(p, "/livox/imu", "sensor_msgs/msg/Imu", sensor_data_qos());
  // Both writers are discovered within the timeout; the incompatible one must not be hidden.
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  EndpointStatus s = sub.status();
  while ((s.matched < 1 || s.incompatible_qos_total < 1) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
    s = sub.status();
  }
  EXPECT_EQ(s.matched, 1);
  EXPECT_EQ(s.incompatible_qos_total, 1);
  EXPECT_EQ(s.incompatible_policy, "reliability");
  const MatchResult r = sub.wait_for_publishers(100ms);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.message, StartsWith("QoS mismatch on /livox/imu: reliability"));
}

TEST(DdsQosMismatch, NoPublisherIsReportedByName) {
  Participant p(test::loopback_options());
  Subscriber sub(p, "/nobody/publishes", "sensor_msgs/msg/Imu");
  const MatchResult r = sub.wait_for_publishers(200ms);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no publisher matched /nobody/publishes within 200 ms");
  EXPECT_EQ(r.status.matched, 0);
  EXPECT_EQ(r.status.incompatible_qos_total, 0);
}

TEST(DdsDiscovery, ShowsRosNameTypeAndBestEffortWriters) {
  const ParticipantOptions opts = test::loopback_options();
  Participant tools(opts);
  Participant other(opts);  // same domain, another participant: not "own"
  Publisher imu(other, "/discovery_test/imu", "sensor_msgs/msg/Imu", sensor_data_qos());
  Publisher odom(other, "/discovery_test/odom", "nav_msgs/msg/Odometry", ros_default_qos());
  Publisher mine(tools, "/discovery_test/mine", "nav_msgs/msg/Odometry");
  TopicDiscovery discovery(tools);
  std::vector<DiscoveredTopic> topics;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (topics.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
    topics = discovery.poll();
  }
  ASSERT_EQ(topics.size(), 2u);  // sorted by name; our own /discovery_test/mine is left out
  EXPECT_EQ(topics[0].ros_topic, "/discovery_test/imu");
  EXPECT_EQ(topics[0].ros_type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(topics[0].dds_type, "sensor_msgs::msg::dds_::Imu_");
  EXPECT_FALSE(topics[0].reliable);
  EXPECT_EQ(topics[1].ros_topic, "/discovery_test/odom");
  EXPECT_EQ(topics[1].ros_type, "nav_msgs/msg/Odometry");
  EXPECT_TRUE(topics[1].reliable);
  EXPECT_EQ(topics[1].publishers, 1);
}

}  // namespace
}  // namespace frlio::dds
