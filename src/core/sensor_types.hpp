// Sensor data as the estimator sees it: IMU samples and LiDAR points/packets/scans, no ROS types.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace frlio::core {

/// One IMU sample as delivered by the sensor. Acceleration keeps the sensor's unit (the Livox
/// driver sends g); core::AccelerationUnit normalisation converts it once for every consumer.
struct ImuSample {
  int64_t t_ns = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();  ///< body angular rate, rad/s
  Eigen::Vector3d acc_raw = Eigen::Vector3d::Zero();     ///< specific force, sensor units
};

/// One LiDAR return in the LiDAR frame.
struct LidarPoint {
  float x_m = 0, y_m = 0, z_m = 0;
  float intensity = 0;
  int64_t t_ns = 0;  ///< absolute capture time
  uint8_t line = 0;
  uint8_t tag = 0;
};

/// A group of points as one message brought them (a 100 Hz Livox packet or a whole cloud).
struct LidarPacket {
  int64_t stamp_ns = 0;  ///< message time (Livox: timebase = first point time)
  std::vector<LidarPoint> points;
};

/// Points of one scan window [start_ns, end_ns], sorted by time.
struct LidarScan {
  int64_t start_ns = 0;
  int64_t end_ns = 0;
  std::vector<LidarPoint> points;
};

}  // namespace frlio::core
