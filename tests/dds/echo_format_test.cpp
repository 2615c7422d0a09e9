#include "dds/echo_format.hpp"

#include <gtest/gtest.h>

#include "io/codec/cdr.hpp"

namespace frlio::dds {
namespace {

TEST(EchoFormat, PoseStampedAsRos2EchoPrintsIt) {
  io::msg::PoseStamped m;
  m.header.stamp = {12, 500};
  m.header.frame_id = "map";
  m.pose.position = {1.0, -2.5, 3.0};
  m.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  const std::string want =
      "header:\n  stamp:\n    sec: 12\n    nanosec: 500\n  frame_id: 'map'\n"
      "pose:\n  position:\n    x: 1.0\n    y: -2.5\n    z: 3.0\n"
      "  orientation:\n    x: 0.0\n    y: 0.0\n    z: 0.0\n    w: 1.0\n";
  EXPECT_EQ(to_yaml(m), want);
  const EchoResult r = cdr_to_yaml("geometry_msgs/msg/PoseStamped", io::codec::encode_cdr(m));
  EXPECT_TRUE(r.check.ok());
  EXPECT_EQ(r.text, want);
}

TEST(EchoFormat, SequencesOfStructsAndLongArrays) {
  io::msg::CustomMsg m;
  m.point_num = 2;
  m.points.resize(2);
  m.points[1].x = 0.5f;
  m.rsvd = {1, 2, 3};
  const std::string text = to_yaml(m, 2);
  EXPECT_NE(text.find("rsvd: [1, 2, '...' (3 elements)]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("points:\n- offset_time: 0\n  x: 0.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("- offset_time: 0\n  x: 0.5\n"), std::string::npos) << text;
}

TEST(EchoFormat, UndecodableAndUnknownTypesAreReported) {
  const std::vector<uint8_t> junk{0x00, 0x01, 0x00, 0x00, 0x01};
  const EchoResult bad = cdr_to_yaml("nav_msgs/msg/Odometry", junk);
  EXPECT_EQ(bad.check.reject, SampleReject::kDecode);
  EXPECT_TRUE(bad.text.empty());
  const EchoResult unknown = cdr_to_yaml("std_msgs/msg/String", junk);
  EXPECT_EQ(unknown.check.reject, SampleReject::kDecode);
  EXPECT_EQ(unknown.check.detail, "no decoder for type std_msgs/msg/String");
}

}  // namespace
}  // namespace frlio::dds
