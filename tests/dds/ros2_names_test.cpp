#include "dds/ros2_names.hpp"

#include <gtest/gtest.h>

#include "dds/participant.hpp"

namespace frlio::dds {
namespace {

TEST(Ros2Names, TopicMapping) {
  EXPECT_EQ(ros_topic_to_dds("/odom").value(), "rt/odom");
  EXPECT_EQ(ros_topic_to_dds("livox/imu").value(), "rt/livox/imu");
  EXPECT_EQ(ros_topic_to_dds("/fmu/in/vehicle_visual_odometry").value(),
            "rt/fmu/in/vehicle_visual_odometry");
  EXPECT_FALSE(ros_topic_to_dds(""));
  EXPECT_FALSE(ros_topic_to_dds("/"));
  EXPECT_FALSE(ros_topic_to_dds("/a//b"));
  EXPECT_FALSE(ros_topic_to_dds("/a/"));
  EXPECT_FALSE(ros_topic_to_dds("/odom rate"));
  EXPECT_EQ(dds_topic_to_ros("rt/odom").value(), "/odom");
  EXPECT_FALSE(dds_topic_to_ros("DCPSPublication"));
  EXPECT_FALSE(dds_topic_to_ros("rt/"));
  EXPECT_FALSE(dds_topic_to_ros("rq/add_two_intsRequest"));
}

TEST(Ros2Names, TypeMapping) {
  EXPECT_EQ(ros_type_to_dds("nav_msgs/msg/Odometry").value(), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(ros_type_to_dds("px4_msgs/msg/VehicleOdometry").value(),
            "px4_msgs::msg::dds_::VehicleOdometry_");
  EXPECT_FALSE(ros_type_to_dds("nav_msgs/Odometry"));
  EXPECT_FALSE(ros_type_to_dds("nav_msgs/srv/Odometry"));
  EXPECT_EQ(dds_type_to_ros("sensor_msgs::msg::dds_::Imu_").value(), "sensor_msgs/msg/Imu");
  EXPECT_FALSE(dds_type_to_ros("sensor_msgs::msg::Imu"));
  EXPECT_FALSE(dds_type_to_ros("DDS::ParticipantBuiltinTopicData"));
}

TEST(Ros2Names, SupportedTypesAreTheBriefsNine) {
  const std::vector<std::string> want{"diagnostic_msgs/msg/DiagnosticArray",
                                      "geometry_msgs/msg/PoseStamped",
                                      "livox_ros_driver2/msg/CustomMsg",
                                      "nav_msgs/msg/Odometry",
                                      "nav_msgs/msg/Path",
                                      "px4_msgs/msg/VehicleOdometry",
                                      "sensor_msgs/msg/Imu",
                                      "sensor_msgs/msg/PointCloud2",
                                      "tf2_msgs/msg/TFMessage"};
  EXPECT_EQ(supported_ros_types(), want);
  EXPECT_FALSE(is_supported_ros_type("std_msgs/msg/String"));
}

TEST(CycloneConfig, LoopbackXmlHasTheVerifiedElements) {
  ParticipantOptions o;
  EXPECT_EQ(cyclone_config_xml(o), "");  // environment / defaults
  o.localhost_only = true;
  const std::string xml = cyclone_config_xml(o);
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  ParticipantOptions eth;
  eth.network_interface = "eth0";
  EXPECT_NE(cyclone_config_xml(eth).find("<NetworkInterface name=\"eth0\"/>"), std::string::npos);
  EXPECT_EQ(cyclone_config_xml(eth).find("Peer"), std::string::npos);
}

}  // namespace
}  // namespace frlio::dds
