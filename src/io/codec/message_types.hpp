// The message structs the codecs support, as a compile-time list (CodecMessage concept).
#pragma once

#include <type_traits>

#include "io/msg/diagnostic.hpp"
#include "io/msg/geometry.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"
#include "io/msg/odometry.hpp"
#include "io/msg/point_cloud2.hpp"
#include "io/msg/px4.hpp"
#include "io/msg/time.hpp"

namespace frlio::io::codec {

template <class T, class... Ts>
inline constexpr bool kIsOneOf = (std::is_same_v<T, Ts> || ...);

/// Every io::msg struct with a CDR and ROS 1 codec.
template <class T>
concept CodecMessage =
    kIsOneOf<T, msg::Time, msg::Header, msg::Point, msg::Vector3, msg::Quaternion, msg::Pose,
             msg::PoseWithCovariance, msg::Twist, msg::TwistWithCovariance, msg::PoseStamped,
             msg::Transform, msg::TransformStamped, msg::Imu, msg::PointField, msg::PointCloud2,
             msg::CustomPoint, msg::CustomMsg, msg::Odometry, msg::Path, msg::TFMessage,
             msg::KeyValue, msg::DiagnosticStatus, msg::DiagnosticArray, msg::VehicleOdometry>;

/// ROS 2 type name of a supported struct, e.g. "sensor_msgs/msg/Imu".
template <CodecMessage T>
const char* ros2_type_name();

}  // namespace frlio::io::codec
