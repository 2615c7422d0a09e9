// One IMU-rate output of the flight layer: pose, body twist, covariances and health.
#pragma once

#include <cstdint>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::flight {

/// Trust in an output. The numbers are the codes in CSV files and recordings.
enum class Health {
  kCorrected = 0,  ///< the anchor is a recent IESKF correction
  /// The anchor is a recent correction, but its registration was degenerate (the estimator's
  /// kDegraded: the surfaces leave one direction nearly unconstrained, e.g. along a corridor).
  /// The pose covariance carries how much; position along that direction may drift.
  kDegraded = 3,
  kImuOnly = 1,  ///< no correction for corrected_max_age_s: dead reckoning since imu_only_since_ns
  kInvalid = 2,  ///< IMU-only beyond the horizon, or no usable state: do not fly on it
};
[[nodiscard]] std::string_view to_string(Health health);

struct FlightOutput {
  int64_t t_ns = 0;  ///< the IMU sample's time

  // Published (filtered) values. Frames: w world (z up), i body = IMU.
  Eigen::Vector3d p_w_i = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_i = Eigen::Vector3d::Zero();      ///< body linear velocity, m/s (EMA)
  Eigen::Vector3d omega_i = Eigen::Vector3d::Zero();  ///< body angular velocity, rad/s (EMA)

  // Unfiltered values beside the filtered ones.
  Eigen::Vector3d p_w_i_raw = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i_raw = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_w_raw = Eigen::Vector3d::Zero();      ///< world velocity, m/s
  Eigen::Vector3d v_i_raw = Eigen::Vector3d::Zero();      ///< v_i = R_w_iᵀ v_w
  Eigen::Vector3d omega_i_raw = Eigen::Vector3d::Zero();  ///< ω_m − b_g
  /// Kinematic acceleration in body axes, Rᵀ(R(a_m − b_a) + g), m/s² (gravity removed): what the
  /// predictive velocity filter integrates.
  Eigen::Vector3d a_i_raw = Eigen::Vector3d::Zero();

  /// Pose covariance in ROS order (x, y, z, rot_x, rot_y, rot_z), rotation in the world frame.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Twist covariance in ROS order (v_x, v_y, v_z, ω_x, ω_y, ω_z), body frame.
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();

  Health health = Health::kInvalid;
  int64_t imu_only_since_ns = 0;  ///< valid when health != kCorrected
  double correction_age_s = 0.0;  ///< t_ns − time of the last IESKF correction
  uint32_t reset_counter = 0;     ///< bumped on every discontinuity (re-init, large anchor jump)
};

}  // namespace frlio::flight
