// .msg texts of the supported ROS 2 types, ros2msg schema assembly and type-name mapping.
//
// Texts are the upstream ROS 2 interface files (Humble/Jazzy common_interfaces, livox_ros_driver2,
// px4_msgs main): these are interface definitions that tools (Foxglove, rosbag2, ros2 bag info)
// read back, so they must match the upstream field lists exactly. See docs/io_codec.md for which
// texts were checked verbatim against upstream and which have comments reconstructed.
#include "io/codec/message_definitions.hpp"

#include <algorithm>
#include <set>

namespace frlio::io::codec {

namespace {

struct Definition {
  std::string_view type;  ///< "pkg/msg/Name"
  std::string_view text;
};

constexpr Definition kDefinitions[] = {
    {"builtin_interfaces/msg/Time",
     R"(# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
)"},
    {"std_msgs/msg/Header",
     R"(# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
)"},
    {"geometry_msgs/msg/Point",
     R"(# This contains the position of a point in free space
float64 x
float64 y
float64 z
)"},
    {"geometry_msgs/msg/Vector3",
     R"(# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
)"},
    {"geometry_msgs/msg/Quaternion",
     R"(# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
)"},
    {"geometry_msgs/msg/Pose",
     R"(# A representation of pose in free space, composed of position and orientation.

Point position
Quaternion orientation
)"},
    {"geometry_msgs/msg/PoseWithCovariance",
     R"(# This represents a pose in free space with uncertainty.

Pose pose

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
)"},
    {"geometry_msgs/msg/Twist",
     R"(# This expresses velocity in free space broken into its linear and angular parts.

Vector3  linear
Vector3  angular
)"},
    {"geometry_msgs/msg/TwistWithCovariance",
     R"(# This expresses velocity in free space with uncertainty.

Twist twist

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
)"},
    {"geometry_msgs/msg/PoseStamped",
     R"(# A Pose with reference coordinate frame and timestamp

std_msgs/Header header
Pose pose
)"},
    {"geometry_msgs/msg/Transform",
     R"(# This represents the transform between two coordinate frames in free space.

Vector3 translation
Quaternion rotation
)"},
    {"geometry_msgs/msg/TransformStamped",
     R"(# This expresses a transform from coordinate frame header.frame_id
# to the coordinate frame child_frame_id at the time of header.stamp
#
# This message is mostly used by the
# <a href="https://docs.ros.org/en/rolling/p/tf2/">tf2</a> package.
# See its documentation for more information.
#
# The child_frame_id is necessary in addition to the frame_id
# in the Header to communicate the full reference for the transform
# in a self contained message.

# The frame id in the header is used as the reference frame of this transform.
std_msgs/Header header

# The frame id of the child frame to which this transform points.
string child_frame_id

# Translation and rotation in 3-dimensions of child_frame_id from header.frame_id.
Transform transform
)"},
    {"sensor_msgs/msg/Imu",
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
)"},
    {"sensor_msgs/msg/PointField",
     R"(# This message holds the description of one point entry in the
# PointCloud2 message format.
uint8 INT8    = 1
uint8 UINT8   = 2
uint8 INT16   = 3
uint8 UINT16  = 4
uint8 INT32   = 5
uint8 UINT32  = 6
uint8 FLOAT32 = 7
uint8 FLOAT64 = 8

# Common PointField names are x, y, z, intensity, rgb, rgba
string name      # Name of field
uint32 offset    # Offset from start of point struct
uint8  datatype  # Datatype enumeration, see above
uint32 count     # How many elements in the field
)"},
    {"sensor_msgs/msg/PointCloud2",
     R"(# This message holds a collection of N-dimensional points, which may
# contain additional information such as normals, intensity, etc. The
# point data is stored as a binary blob, its layout described by the
# contents of the "fields" array.
#
# The point cloud data may be organized 2d (image-like) or 1d (unordered).
# Point clouds organized as 2d images may be produced by camera depth sensors
# such as stereo or time-of-flight.

# Time of sensor data acquisition, and the coordinate frame ID (for 3d points).
std_msgs/Header header

# 2D structure of the point cloud. If the cloud is unordered, height is
# 1 and width is the length of the point cloud.
uint32 height
uint32 width

# Describes the channels and their layout in the binary data blob.
PointField[] fields

bool    is_bigendian # Is this data bigendian?
uint32  point_step   # Length of a point in bytes
uint32  row_step     # Length of a row in bytes
uint8[] data         # Actual point data, size is (row_step*height)

bool is_dense        # True if there are no invalid points
)"},
    {"livox_ros_driver2/msg/CustomPoint",
     R"(# Livox costom pointcloud format.

uint32 offset_time      # offset time relative to the base time
float32 x               # X axis, unit:m
float32 y               # Y axis, unit:m
float32 z               # Z axis, unit:m
uint8 reflectivity      # reflectivity, 0~255
uint8 tag               # livox tag
uint8 line              # laser number in lidar
)"},
    {"livox_ros_driver2/msg/CustomMsg",
     R"(# Livox publish pointcloud msg format.

std_msgs/Header header    # ROS standard message header
uint64 timebase           # The time of first point
uint32 point_num          # Total number of pointclouds
uint8  lidar_id           # Lidar device id number
uint8[3]  rsvd            # Reserved use
CustomPoint[] points      # Pointcloud data
)"},
    {"nav_msgs/msg/Odometry",
     R"(# This represents an estimate of a position and velocity in free space.
# The pose in this message should be specified in the coordinate frame given by header.frame_id
# The twist in this message should be specified in the coordinate frame given by the child_frame_id

# Includes the frame id of the pose parent.
std_msgs/Header header

# Frame id the pose points to. The twist is in this coordinate frame.
string child_frame_id

# Estimated pose that is typically relative to a fixed world frame.
geometry_msgs/PoseWithCovariance pose

# Estimated linear and angular velocity relative to child_frame_id.
geometry_msgs/TwistWithCovariance twist
)"},
    {"nav_msgs/msg/Path",
     R"(# An array of poses that represents a Path for a robot to follow.

# Indicates the frame_id of the path.
std_msgs/Header header

# Array of poses to follow.
geometry_msgs/PoseStamped[] poses
)"},
    {"tf2_msgs/msg/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
    {"diagnostic_msgs/msg/KeyValue",
     R"(# What to label this value when viewing.
string key
# A value to track over time.
string value
)"},
    {"diagnostic_msgs/msg/DiagnosticStatus",
     R"(# This message holds the status of an individual component of the robot.

# Possible levels of operations.
byte OK=0
byte WARN=1
byte ERROR=2
byte STALE=3

# Level of operation enumerated above.
byte level
# A description of the test/component reporting.
string name
# A description of the status.
string message
# A hardware unique string.
string hardware_id
# An array of values associated with the status.
KeyValue[] values
)"},
    {"diagnostic_msgs/msg/DiagnosticArray",
     R"(# This message is used to send diagnostic information about the state of the robot.
std_msgs/Header header # for timestamp
DiagnosticStatus[] status # an array of components being reported on
)"},
    {"px4_msgs/msg/VehicleOdometry",
     R"(# Vehicle odometry data
#
# Fits ROS REP 147 for aerial vehicles

uint32 MESSAGE_VERSION = 0

uint64 timestamp         # [us] Time since system start
uint64 timestamp_sample  # [us] Timestamp sample

uint8 pose_frame              # [@enum POSE_FRAME] Position and orientation frame of reference
uint8 POSE_FRAME_UNKNOWN = 0  # Unknown frame
uint8 POSE_FRAME_NED     = 1  # North-East-Down (NED) navigation frame. Aligned with True North.
uint8 POSE_FRAME_FRD     = 2  # Forward-Right-Down (FRD) frame. Constant arbitrary heading offset from True North. Z is down.

float32[3] position  # [m] [@frame local frame] [@invalid NaN If invalid/unknown] Position. Origin is position of GC at startup.
float32[4] q         # [-] [@invalid NaN First value if invalid/unknown] Attitude (expressed as a quaternion) relative to pose reference frame at current location. Follows the Hamiltonian convention (w, x, y, z, right-handed, passive rotations from body to world)

uint8 velocity_frame               # [@enum VELOCITY_FRAME] Reference frame of the velocity data
uint8 VELOCITY_FRAME_UNKNOWN  = 0  # Unknown frame
uint8 VELOCITY_FRAME_NED      = 1  # NED navigation frame at current position.
uint8 VELOCITY_FRAME_FRD      = 2  # FRD navigation frame at current position. Constant arbitrary heading offset from True North. Z is down.
uint8 VELOCITY_FRAME_BODY_FRD = 3  # FRD body-fixed frame

float32[3] velocity          # [m/s] [@frame @velocity_frame] [@invalid NaN If invalid/unknown] Velocity.
float32[3] angular_velocity  # [rad/s] [@frame @VELOCITY_FRAME_BODY_FRD] [@invalid NaN If invalid/unknown] Angular velocity in body-fixed frame

float32[3] position_variance     # [m^2] Variance of position error
float32[3] orientation_variance  # [rad^2] Variance of orientation/attitude error (expressed in body frame)
float32[3] velocity_variance     # [m^2/s^2] Variance of velocity error

uint8 reset_counter  # [-] Reset counter. Counts reset events on attitude, velocity and position.
int8 quality         # [-] [@invalid 0] Quality. Unused.

# TOPICS vehicle_odometry vehicle_mocap_odometry vehicle_visual_odometry
# TOPICS estimator_odometry
)"},
};

constexpr std::string_view kMsgInfix = "/msg/";

bool is_primitive(std::string_view t) {
  constexpr std::string_view kPrimitives[] = {"bool",   "byte",  "char",   "float32", "float64",
                                              "int8",   "uint8", "int16",  "uint16",  "int32",
                                              "uint32", "int64", "uint64", "string",  "wstring"};
  return std::find(std::begin(kPrimitives), std::end(kPrimitives), t) != std::end(kPrimitives);
}

/// "pkg/msg/Name" or "pkg/Name" -> "pkg/msg/Name"; anything else unchanged.
std::string normalize(std::string_view type) {
  if (type.find(kMsgInfix) != std::string_view::npos) return std::string(type);
  const auto slash = type.find('/');
  if (slash == std::string_view::npos) return std::string(type);
  return std::string(type.substr(0, slash)) + std::string(kMsgInfix) +
         std::string(type.substr(slash + 1));
}

/// "pkg/msg/Name" -> "pkg/Name" (the form used after "MSG: " and for sorting).
std::string short_name(std::string_view ros2_type) {
  const auto pos = ros2_type.find(kMsgInfix);
  if (pos == std::string_view::npos) return std::string(ros2_type);
  return std::string(ros2_type.substr(0, pos)) + "/" +
         std::string(ros2_type.substr(pos + kMsgInfix.size()));
}

const Definition* find_definition(std::string_view type) {
  const std::string full = normalize(type);
  for (const Definition& d : kDefinitions) {
    if (d.type == full) return &d;
  }
  return nullptr;
}

/// Direct dependencies as short names ("pkg/Name"), sorted and unique, like rosbag2's std::set.
std::set<std::string> dependencies_short(const Definition& def) {
  const std::string_view own_pkg = def.type.substr(0, def.type.find('/'));
  std::set<std::string> deps;
  std::string_view text = def.text;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    line = line.substr(0, line.find('#'));
    const auto begin = line.find_first_not_of(" \t");
    if (begin == std::string_view::npos) continue;
    line = line.substr(begin);
    std::string_view type = line.substr(0, line.find_first_of(" \t"));
    type = type.substr(0, type.find('['));   // T[], T[N], T[<=N]
    type = type.substr(0, type.find("<="));  // string<=N
    if (is_primitive(type)) continue;
    if (type == "Header") {
      deps.insert("std_msgs/Header");
    } else if (type.find('/') != std::string_view::npos) {
      deps.insert(short_name(type));
    } else {
      deps.insert(std::string(own_pkg) + "/" + std::string(type));
    }
  }
  return deps;
}

/// rosbag2's full-text assembly: pre-order depth-first over sorted dependency sets, each type
/// appended once. Returns false if a dependency has no definition.
bool append_dependencies(const Definition& def, std::set<std::string>& seen, std::string& out) {
  for (const std::string& dep : dependencies_short(def)) {
    if (!seen.insert(dep).second) continue;
    const Definition* d = find_definition(dep);
    if (d == nullptr) return false;
    out += '\n';
    out.append(80, '=');
    out += "\nMSG: ";
    out += dep;
    out += '\n';
    out += d->text;
    if (!append_dependencies(*d, seen, out)) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string_view> message_definition(std::string_view ros2_type) {
  const Definition* d = find_definition(ros2_type);
  if (d == nullptr) return std::nullopt;
  return d->text;
}

std::optional<std::string> ros2msg_schema(std::string_view ros2_type) {
  const Definition* d = find_definition(ros2_type);
  if (d == nullptr) return std::nullopt;
  std::string out(d->text);
  std::set<std::string> seen;
  if (!append_dependencies(*d, seen, out)) return std::nullopt;
  return out;
}

std::vector<std::string> direct_dependencies(std::string_view ros2_type) {
  std::vector<std::string> out;
  const Definition* d = find_definition(ros2_type);
  if (d == nullptr) return out;
  for (const std::string& dep : dependencies_short(*d)) out.push_back(normalize(dep));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> known_ros2_types() {
  std::vector<std::string> out;
  for (const Definition& d : kDefinitions) out.emplace_back(d.type);
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<std::string> ros1_to_ros2_type(std::string_view ros1_type) {
  const auto slash = ros1_type.find('/');
  if (slash == std::string_view::npos || slash == 0 || slash + 1 >= ros1_type.size()) {
    return std::nullopt;
  }
  if (ros1_type.find(kMsgInfix) != std::string_view::npos) return std::string(ros1_type);
  if (ros1_type.find('/', slash + 1) != std::string_view::npos) return std::nullopt;
  const std::string_view pkg = ros1_type.substr(0, slash);
  const std::string_view name = ros1_type.substr(slash + 1);
  if (pkg == "tf" && name == "tfMessage") return std::string("tf2_msgs/msg/TFMessage");
  // The Livox ROS 1 driver's package is livox_ros_driver; the same messages in ROS 2 live in
  // livox_ros_driver2 (livox_ros_driver2's own ROS 1 build already uses that name).
  if (pkg == "livox_ros_driver") return "livox_ros_driver2/msg/" + std::string(name);
  return std::string(pkg) + std::string(kMsgInfix) + std::string(name);
}

std::optional<std::string> ros2_to_ros1_type(std::string_view ros2_type) {
  const auto slash = ros2_type.find('/');
  if (slash == std::string_view::npos || slash == 0 || slash + 1 >= ros2_type.size()) {
    return std::nullopt;
  }
  if (ros2_type.find(kMsgInfix) == std::string_view::npos) {
    if (ros2_type.find('/', slash + 1) != std::string_view::npos) return std::nullopt;
    return std::string(ros2_type);
  }
  if (ros2_type.find(kMsgInfix) != slash) return std::nullopt;
  if (ros2_type.size() == slash + kMsgInfix.size()) return std::nullopt;
  return short_name(ros2_type);
}

}  // namespace frlio::io::codec
