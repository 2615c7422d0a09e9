// Internal: the field list of every message struct, in wire order, for the CDR and ROS 1 codecs.
// Include only from codec .cpp files (templates; keeps public headers light).
#pragma once

#include "io/msg/diagnostic.hpp"
#include "io/msg/geometry.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/odometry.hpp"
#include "io/msg/point_cloud2.hpp"
#include "io/msg/px4.hpp"
#include "io/msg/time.hpp"

namespace frlio::io::codec::detail {

/// Fields<T>::apply(v, m) calls v(name, member) for every member of T in .msg order. M is T or
/// const T, so the same list drives encoders and decoders.
template <class T>
struct Fields;

#define FRLIO_CODEC_FIELDS(Type, body) \
  template <>                          \
  struct Fields<msg::Type> {           \
    template <class V, class M>        \
    static void apply(V& v, M& m) {    \
      body;                            \
    }                                  \
  }

FRLIO_CODEC_FIELDS(Time, v("sec", m.sec); v("nanosec", m.nanosec));
FRLIO_CODEC_FIELDS(Header, v("stamp", m.stamp); v("frame_id", m.frame_id));
FRLIO_CODEC_FIELDS(Point, v("x", m.x); v("y", m.y); v("z", m.z));
FRLIO_CODEC_FIELDS(Vector3, v("x", m.x); v("y", m.y); v("z", m.z));
FRLIO_CODEC_FIELDS(Quaternion, v("x", m.x); v("y", m.y); v("z", m.z); v("w", m.w));
FRLIO_CODEC_FIELDS(Pose, v("position", m.position); v("orientation", m.orientation));
FRLIO_CODEC_FIELDS(PoseWithCovariance, v("pose", m.pose); v("covariance", m.covariance));
FRLIO_CODEC_FIELDS(Twist, v("linear", m.linear); v("angular", m.angular));
FRLIO_CODEC_FIELDS(TwistWithCovariance, v("twist", m.twist); v("covariance", m.covariance));
FRLIO_CODEC_FIELDS(PoseStamped, v("header", m.header); v("pose", m.pose));
FRLIO_CODEC_FIELDS(Transform, v("translation", m.translation); v("rotation", m.rotation));
FRLIO_CODEC_FIELDS(TransformStamped, v("header", m.header); v("child_frame_id", m.child_frame_id);
                   v("transform", m.transform));
FRLIO_CODEC_FIELDS(Imu, v("header", m.header); v("orientation", m.orientation);
                   v("orientation_covariance", m.orientation_covariance);
                   v("angular_velocity", m.angular_velocity);
                   v("angular_velocity_covariance", m.angular_velocity_covariance);
                   v("linear_acceleration", m.linear_acceleration);
                   v("linear_acceleration_covariance", m.linear_acceleration_covariance));
FRLIO_CODEC_FIELDS(PointField, v("name", m.name); v("offset", m.offset); v("datatype", m.datatype);
                   v("count", m.count));
FRLIO_CODEC_FIELDS(PointCloud2, v("header", m.header); v("height", m.height); v("width", m.width);
                   v("fields", m.fields); v("is_bigendian", m.is_bigendian);
                   v("point_step", m.point_step); v("row_step", m.row_step); v("data", m.data);
                   v("is_dense", m.is_dense));
FRLIO_CODEC_FIELDS(CustomPoint, v("offset_time", m.offset_time); v("x", m.x); v("y", m.y);
                   v("z", m.z); v("reflectivity", m.reflectivity); v("tag", m.tag);
                   v("line", m.line));
FRLIO_CODEC_FIELDS(CustomMsg, v("header", m.header); v("timebase", m.timebase);
                   v("point_num", m.point_num); v("lidar_id", m.lidar_id); v("rsvd", m.rsvd);
                   v("points", m.points));
FRLIO_CODEC_FIELDS(Odometry, v("header", m.header); v("child_frame_id", m.child_frame_id);
                   v("pose", m.pose); v("twist", m.twist));
FRLIO_CODEC_FIELDS(Path, v("header", m.header); v("poses", m.poses));
FRLIO_CODEC_FIELDS(TFMessage, v("transforms", m.transforms));
FRLIO_CODEC_FIELDS(KeyValue, v("key", m.key); v("value", m.value));
FRLIO_CODEC_FIELDS(DiagnosticStatus, v("level", m.level); v("name", m.name);
                   v("message", m.message); v("hardware_id", m.hardware_id); v("values", m.values));
FRLIO_CODEC_FIELDS(DiagnosticArray, v("header", m.header); v("status", m.status));
FRLIO_CODEC_FIELDS(VehicleOdometry, v("timestamp", m.timestamp);
                   v("timestamp_sample", m.timestamp_sample); v("pose_frame", m.pose_frame);
                   v("position", m.position); v("q", m.q); v("velocity_frame", m.velocity_frame);
                   v("velocity", m.velocity); v("angular_velocity", m.angular_velocity);
                   v("position_variance", m.position_variance);
                   v("orientation_variance", m.orientation_variance);
                   v("velocity_variance", m.velocity_variance); v("reset_counter", m.reset_counter);
                   v("quality", m.quality));

#undef FRLIO_CODEC_FIELDS

}  // namespace frlio::io::codec::detail

/// X-macro over every supported struct with its ROS 2 type name, for explicit instantiations.
#define FRLIO_CODEC_FOR_EACH_MESSAGE(X)                           \
  X(Time, "builtin_interfaces/msg/Time")                          \
  X(Header, "std_msgs/msg/Header")                                \
  X(Point, "geometry_msgs/msg/Point")                             \
  X(Vector3, "geometry_msgs/msg/Vector3")                         \
  X(Quaternion, "geometry_msgs/msg/Quaternion")                   \
  X(Pose, "geometry_msgs/msg/Pose")                               \
  X(PoseWithCovariance, "geometry_msgs/msg/PoseWithCovariance")   \
  X(Twist, "geometry_msgs/msg/Twist")                             \
  X(TwistWithCovariance, "geometry_msgs/msg/TwistWithCovariance") \
  X(PoseStamped, "geometry_msgs/msg/PoseStamped")                 \
  X(Transform, "geometry_msgs/msg/Transform")                     \
  X(TransformStamped, "geometry_msgs/msg/TransformStamped")       \
  X(Imu, "sensor_msgs/msg/Imu")                                   \
  X(PointField, "sensor_msgs/msg/PointField")                     \
  X(PointCloud2, "sensor_msgs/msg/PointCloud2")                   \
  X(CustomPoint, "livox_ros_driver2/msg/CustomPoint")             \
  X(CustomMsg, "livox_ros_driver2/msg/CustomMsg")                 \
  X(Odometry, "nav_msgs/msg/Odometry")                            \
  X(Path, "nav_msgs/msg/Path")                                    \
  X(TFMessage, "tf2_msgs/msg/TFMessage")                          \
  X(KeyValue, "diagnostic_msgs/msg/KeyValue")                     \
  X(DiagnosticStatus, "diagnostic_msgs/msg/DiagnosticStatus")     \
  X(DiagnosticArray, "diagnostic_msgs/msg/DiagnosticArray")       \
  X(VehicleOdometry, "px4_msgs/msg/VehicleOdometry")
