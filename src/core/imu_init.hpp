// Static IMU initialisation: motion check, gravity, gyro bias, accelerometer unit and an
// optional gravity-aligned world frame (FAST-LIO has neither the check nor the levelling).
#pragma once

#include <span>

#include <Eigen/Core>

#include "core/estimator_params.hpp"
#include "core/imu_model.hpp"
#include "core/nav_state.hpp"
#include "core/sensor_types.hpp"

namespace frlio::core {

enum class InitOutcome {
  kOk,
  kNotEnoughData,  ///< window shorter than duration_s or fewer than min_samples
  kMoving,         ///< gyro spread, acc spread or gyro mean above the InitParams bounds
  kBadAccel,       ///< static specific-force norm implausible for the declared/detected unit
};

/// Statistics of the window (raw accelerometer units).
struct InitStatistics {
  int samples = 0;
  double span_s = 0;
  Eigen::Vector3d mean_gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_acc_raw = Eigen::Vector3d::Zero();
  double gyro_std_rad_s = 0;  ///< sqrt(mean |ω_k − ω̄|²) over block means ω_k
  double acc_std_ratio = 0;   ///< sqrt(mean |a_k − ā|²) / |ā| over block means a_k
  int blocks = 0;             ///< motion_block_s blocks the statistics were taken over
};

struct InitResult {
  InitOutcome outcome = InitOutcome::kNotEnoughData;
  InitStatistics stats;
  NavState state;  ///< at the last sample's time (valid when kOk)
  AccelNormaliser normaliser;
};

/// Initialises from a window of samples (time-ordered). Biases: b_g = mean gyro, b_a = 0.
/// gravity_align: R_w_i levels the body (roll/pitch from the mean specific force, yaw 0) and
/// g_w = (0, 0, −G); else R_w_i = I and g_w = −G·ā/|ā| (FAST-LIO).
[[nodiscard]] InitResult static_init(std::span<const ImuSample> samples, const InitParams& params,
                                     const ExtrinsicParams& extrinsic);

/// Attitude that maps the body specific force f_i onto +z_w with yaw (ZYX) zero:
/// R = Ry(pitch) Rx(roll), roll = atan2(f_y, f_z), pitch = atan2(−f_x, √(f_y² + f_z²)).
[[nodiscard]] Eigen::Matrix3d level_attitude(const Eigen::Vector3d& f_i);

/// FAST-LIO's initial error-state covariance (diagonal).
[[nodiscard]] StateMatrix initial_covariance(const InitialCovarianceParams& params);

}  // namespace frlio::core
