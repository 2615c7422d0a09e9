// .msg definitions: field lists agree with the structs, ros2msg schema assembly matches a schema
// captured from a live ROS 2 system, type-name mapping.
#include <gtest/gtest.h>

#include <sstream>

#include "io/codec/message_definitions.hpp"
#include "io/codec/message_fields.hpp"
#include "io/codec/message_types.hpp"
#include "sample_messages.hpp"

namespace frlio::io::codec {
namespace {

/// Field names of a .msg text in order (constants and comments skipped).
std::vector<std::string> msg_field_names(std::string_view text) {
  std::vector<std::string> names;
  std::istringstream in{std::string(text)};
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    std::string type, name;
    if (!(ls >> type >> name)) continue;
    if (name.find('=') != std::string::npos) continue;  // NAME=value
    std::string rest;
    if (ls >> rest && rest[0] == '=') continue;  // NAME = value
    names.push_back(name);
  }
  return names;
}

struct NameCollector {
  template <class T>
  void operator()(const char* name, const T&) {
    names.emplace_back(name);
  }
  std::vector<std::string> names;
};

template <class T>
class DefinitionAllTypes : public ::testing::Test {};
TYPED_TEST_SUITE(DefinitionAllTypes, test::AllMessageTypes);

TYPED_TEST(DefinitionAllTypes, MsgFieldListMatchesStructWireOrder) {
  const auto text = message_definition(ros2_type_name<TypeParam>());
  ASSERT_TRUE(text.has_value()) << ros2_type_name<TypeParam>();
  NameCollector c;
  const TypeParam m{};
  detail::Fields<TypeParam>::apply(c, m);
  EXPECT_EQ(msg_field_names(*text), c.names) << ros2_type_name<TypeParam>();
}

TYPED_TEST(DefinitionAllTypes, SchemaResolvesEveryDependency) {
  const auto schema = ros2msg_schema(ros2_type_name<TypeParam>());
  ASSERT_TRUE(schema.has_value());
  EXPECT_EQ(schema->rfind(*message_definition(ros2_type_name<TypeParam>()), 0), 0u);
}

// The schema foxglove_bridge sent for sensor_msgs/msg/Imu, captured from a live ROS 2 robot
// (public test fixture): rosbag2/MCAP assemble the same text.
constexpr std::string_view kCapturedImuSchema =
    R"(# This is a message to hold data from an IMU (Inertial Measurement Unit)
#
# Accelerations should be in m/s^2 (not in g's), and rotational velocity should be in rad/sec
#
# If the covariance of the measurement is known, it should be filled in (if all you know is the
# variance of each measurement, e.g. from the datasheet, just put those along the diagonal)
# A covariance matrix of all zeros will be interpreted as "covariance unknown", and to use the
# data a covariance will have to be assumed or gotten from some other source
#
# If you have no estimate for one of the data elements (e.g. your IMU doesn't produce an
# orientation estimate), please set element 0 of the associated covariance matrix to -1
# If you are interpreting this message, please check for a value of -1 in the first element of each
# covariance matrix, and disregard the associated estimate.

std_msgs/Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance # Row major x, y z

================================================================================
MSG: geometry_msgs/Quaternion
# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1

================================================================================
MSG: geometry_msgs/Vector3
# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z

================================================================================
MSG: std_msgs/Header
# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id

================================================================================
MSG: builtin_interfaces/Time
# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
)";

TEST(Ros2MsgSchema, ImuMatchesCapturedSchema) {
  const auto schema = ros2msg_schema("sensor_msgs/msg/Imu");
  ASSERT_TRUE(schema.has_value());
  EXPECT_EQ(*schema, kCapturedImuSchema);
}

TEST(Ros2MsgSchema, OdometryDependencyOrderIsDepthFirstSortedUnique) {
  const std::string s = *ros2msg_schema("nav_msgs/msg/Odometry");
  std::vector<std::string> order;
  const std::string sep = std::string(80, '=') + "\nMSG: ";
  for (auto pos = s.find(sep); pos != std::string::npos; pos = s.find(sep, pos + 1)) {
    const auto start = pos + sep.size();
    order.push_back(s.substr(start, s.find('\n', start) - start));
  }
  const std::vector<std::string> expected = {"geometry_msgs/PoseWithCovariance",
                                             "geometry_msgs/Pose",
                                             "geometry_msgs/Point",
                                             "geometry_msgs/Quaternion",
                                             "geometry_msgs/TwistWithCovariance",
                                             "geometry_msgs/Twist",
                                             "geometry_msgs/Vector3",
                                             "std_msgs/Header",
                                             "builtin_interfaces/Time"};
  EXPECT_EQ(order, expected);
  EXPECT_NE(s.find("\n\n" + std::string(80, '=') + "\nMSG: geometry_msgs/PoseWithCovariance\n"),
            std::string::npos);
}

TEST(Ros2MsgSchema, CustomMsgResolvesRelativeNames) {
  EXPECT_EQ(direct_dependencies("livox_ros_driver2/msg/CustomMsg"),
            (std::vector<std::string>{"livox_ros_driver2/msg/CustomPoint", "std_msgs/msg/Header"}));
  EXPECT_EQ(direct_dependencies("sensor_msgs/msg/PointCloud2"),
            (std::vector<std::string>{"sensor_msgs/msg/PointField", "std_msgs/msg/Header"}));
  EXPECT_TRUE(direct_dependencies("px4_msgs/msg/VehicleOdometry").empty());
  EXPECT_FALSE(ros2msg_schema("sensor_msgs/msg/Image").has_value());
  EXPECT_TRUE(message_definition("sensor_msgs/Imu").has_value());  // short form accepted
  EXPECT_EQ(known_ros2_types().size(), 24u);
}

TEST(TypeNames, Ros1ToRos2) {
  EXPECT_EQ(ros1_to_ros2_type("sensor_msgs/Imu"), "sensor_msgs/msg/Imu");
  EXPECT_EQ(ros1_to_ros2_type("livox_ros_driver/CustomMsg"), "livox_ros_driver2/msg/CustomMsg");
  EXPECT_EQ(ros1_to_ros2_type("livox_ros_driver2/CustomMsg"), "livox_ros_driver2/msg/CustomMsg");
  EXPECT_EQ(ros1_to_ros2_type("tf/tfMessage"), "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(ros1_to_ros2_type("nav_msgs/msg/Odometry"), "nav_msgs/msg/Odometry");
  EXPECT_FALSE(ros1_to_ros2_type("Imu").has_value());
  EXPECT_FALSE(ros1_to_ros2_type("/Imu").has_value());
  EXPECT_FALSE(ros1_to_ros2_type("a/b/c").has_value());
}

TEST(TypeNames, Ros2ToRos1) {
  EXPECT_EQ(ros2_to_ros1_type("sensor_msgs/msg/Imu"), "sensor_msgs/Imu");
  EXPECT_EQ(ros2_to_ros1_type("livox_ros_driver2/msg/CustomMsg"), "livox_ros_driver2/CustomMsg");
  EXPECT_EQ(ros2_to_ros1_type("sensor_msgs/Imu"), "sensor_msgs/Imu");
  EXPECT_FALSE(ros2_to_ros1_type("sensor_msgs/msg/").has_value());
  EXPECT_FALSE(ros2_to_ros1_type("nothing").has_value());
}

}  // namespace
}  // namespace frlio::io::codec
