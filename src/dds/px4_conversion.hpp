// Our IMU-rate odometry (ENU world / FLU body) -> px4_msgs/msg/VehicleOdometry (NED or FRD world /
// FRD body) for PX4's uXRCE-DDS topic /fmu/in/vehicle_visual_odometry (interop.md §5).
//
//   positions, world vectors (x, y, z) -> (y, x, -z);  body vectors (x, y, z) -> (x, -y, -z)
//   q_NED_FRD = q_NED_ENU ⊗ q_ENU_FLU ⊗ q_FLU_FRD,  q_NED_ENU = (0, √½, √½, 0),
//   q_FLU_FRD = (0, 1, 0, 0)  (w, x, y, z)
#pragma once

#include <array>
#include <cstdint>

#include "flight/flight_output.hpp"
#include "io/msg/px4.hpp"

namespace frlio::dds {

struct Px4OdometryOptions {
  /// FRD (world-fixed, arbitrary heading) unless the map's x axis is known to point east
  /// (ENU world aligned with north): then NED.
  bool world_is_north_aligned = false;
  /// quality sent while health is kCorrected / kDegraded / kImuOnly (kInvalid sends 0 and NaN
  /// values). EKF2_EV_QMIN drops the source below its value.
  int8_t quality_corrected = 100;
  int8_t quality_degraded = 50;
  int8_t quality_imu_only = 50;
};

/// Converts one output. timestamp = `now_us` (companion clock, µs), timestamp_sample =
/// output.t_ns / 1000. Pose, attitude and velocity use the filtered values; variances come from
/// the covariance diagonals (position and world-rotation x/y swapped like positions, body
/// velocity unchanged). reset_counter is output.reset_counter mod 256. An invalid output sends
/// NaN position/attitude/velocity so EKF2 ignores it.
io::msg::VehicleOdometry to_vehicle_odometry(const flight::FlightOutput& output, uint64_t now_us,
                                             const Px4OdometryOptions& options = {});

/// The attitude part alone: q_ENU_FLU (w, x, y, z) -> q_NED_FRD (w, x, y, z), w >= 0.
std::array<double, 4> enu_flu_to_ned_frd(const std::array<double, 4>& q_enu_flu_wxyz);

}  // namespace frlio::dds
