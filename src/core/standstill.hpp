// Standstill hold: from init until the IMU first shows motion, the vehicle stands where init found
// it, and a zero-velocity pseudo-measurement tells the filter so (ours; FAST-LIO has none).
//
// Why: a drone waits on its skids, rotors spinning, between init and take-off. Where the scene
// constrains a direction weakly (the Mid-360 sees neither floor nor ceiling of the simulated
// arena, so z), the registration alone lets the estimate wander by centimetres while nothing moves
// (docs/estimator.md §Standstill hold). The IMU knows better: the vehicle has not moved as long as
// its mean specific force and rate stay at init's.
//
// The hold is a one-way latch. It ends for good at the first scan interval whose mean gyro or mean
// specific force departs from init's by more than a threshold (a multirotor must tilt, and so
// turn, to accelerate sideways; a take-off changes the thrust), when the corrected position has
// left init's by more than a distance (motion the IMU test missed), or at an IMU gap. It never
// comes back in flight, where a false zero velocity would be dangerous: not even after an
// estimator reset (an IMU clock jump) once the vehicle has moved, since it may be in the air.
#pragma once

#include <Eigen/Core>

#include "core/estimator_params.hpp"
#include "core/nav_state.hpp"

namespace frlio::core {

/// Why the hold ended (kHolding while it lasts).
enum class StandstillState {
  kOff,
  kHolding,
  kReleasedRotation,
  kReleasedAcceleration,
  kReleasedDisplacement,
  kReleasedImuGap
};

class StandstillLatch {
 public:
  explicit StandstillLatch(const StandstillParams& params = {}) : params_(params) {}

  /// Starts holding at init: the init window's mean specific force (m/s², body) and gyro, and
  /// init's position. No-op when the hold is disabled.
  void arm(const Eigen::Vector3d& acc_m_s2, const Eigen::Vector3d& gyro_rad_s,
           const Eigen::Vector3d& p_w);

  /// One scan interval's mean IMU input (normalised, as the propagation uses it).
  void observe_interval(const Eigen::Vector3d& mean_acc_m_s2,
                        const Eigen::Vector3d& mean_gyro_rad_s);
  /// An IMU gap in the interval: what happened in it is unknown, so the hold ends.
  void observe_gap();
  /// The corrected position after a scan.
  void observe_position(const Eigen::Vector3d& p_w);

  [[nodiscard]] bool holding() const { return state_ == StandstillState::kHolding; }
  /// The hold was armed and has ended: the vehicle has moved since init.
  [[nodiscard]] bool released() const {
    return state_ != StandstillState::kOff && state_ != StandstillState::kHolding;
  }
  [[nodiscard]] StandstillState state() const { return state_; }

 private:
  StandstillParams params_;
  StandstillState state_ = StandstillState::kOff;
  Eigen::Vector3d acc0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
};

/// Kalman update with the measurement v_w = 0 (σ per axis): linear in the error state, so one
/// step is exact. The position, and everything else correlated with the velocity, moves with it.
/// A non-finite velocity or velocity covariance leaves x and P unchanged.
void fuse_zero_velocity(NavState& x, StateMatrix& P, double sigma_m_s);

}  // namespace frlio::core
