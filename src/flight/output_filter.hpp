// Low-noise output: EMA on body linear/angular velocity (after rotation to body frame) and SLERP on
// orientation (the paper's §5), optionally with prediction steps (the IMU's acceleration for the
// velocity, the filtered rates for the pose) so the filters smooth noise and correction jumps
// without lagging the motion.
#pragma once

#include "flight/flight_output.hpp"
#include "flight/flight_params.hpp"

namespace frlio::flight {

class OutputFilter {
 public:
  /// position_mode applies to PoseFilterMode::kPredictive only (kPaper keeps the raw position).
  OutputFilter(double alpha, PoseFilterMode mode,
               VelocityFilterMode velocity_mode = VelocityFilterMode::kPaper,
               PositionFilterMode position_mode = PositionFilterMode::kPredictive)
      : alpha_(alpha), mode_(mode), velocity_mode_(velocity_mode), position_mode_(position_mode) {}

  /// Reads the *_raw fields of `out` (a_i_raw and omega_i_raw drive the predictive velocity
  /// filter) and writes the filtered p_w_i, q_w_i, v_i, omega_i.
  /// dt_s is the time since the previous call (ignored on the first call after reset()).
  void apply(FlightOutput& out, double dt_s);
  void reset() { initialised_ = false; }

 private:
  double alpha_;
  PoseFilterMode mode_;
  VelocityFilterMode velocity_mode_;
  PositionFilterMode position_mode_;
  bool initialised_ = false;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_i_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_i_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_i_raw_prev_ = Eigen::Vector3d::Zero();
};

}  // namespace frlio::flight
