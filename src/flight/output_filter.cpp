// Output filter: EMA y ← αx + (1−α)y on body twist, SLERP(q̄, q, α) on orientation.
#include "flight/output_filter.hpp"

#include <Eigen/Geometry>

namespace frlio::flight {

namespace {
Eigen::Quaterniond exp_quaternion(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
}
}  // namespace

void OutputFilter::apply(FlightOutput& out, double dt_s) {
  if (!initialised_) {
    p_ = out.p_w_i_raw;
    q_ = out.q_w_i_raw.normalized();
    v_i_ = out.v_i_raw;
    omega_i_ = out.omega_i_raw;
    omega_i_raw_prev_ = out.omega_i_raw;
    initialised_ = true;
  } else {
    const Eigen::Vector3d v_i_prev = v_i_;
    // Predictive: dv_i/dt = Rᵀa_w − ω × v_i, so the EMA acts on the residual the IMU does not
    // explain (correction jumps, single-step noise) and tracks measured motion without lag.
    const Eigen::Vector3d v_pred =
        velocity_mode_ == VelocityFilterMode::kPredictive
            ? Eigen::Vector3d(v_i_ + dt_s * (out.a_i_raw - out.omega_i_raw.cross(v_i_)))
            : v_i_;
    v_i_ = v_pred + alpha_ * (out.v_i_raw - v_pred);
    omega_i_ = alpha_ * out.omega_i_raw + (1.0 - alpha_) * omega_i_;
    if (mode_ == PoseFilterMode::kPaper) {
      q_ = q_.slerp(alpha_, out.q_w_i_raw).normalized();
      p_ = out.p_w_i_raw;
    } else {
      // Predict with the measured body rate (the gyro mean over the interval: the EMA'd rate would
      // lag on a changing turn) and the filtered velocity, then pull toward the raw pose: the
      // filter only acts on what the rates do not explain (correction jumps), so motion has no
      // lag. Midpoint attitude and mean velocity for the position step (exact to O(dt³) on a
      // steady turn).
      const Eigen::Vector3d omega_mid = 0.5 * (omega_i_raw_prev_ + out.omega_i_raw);
      const Eigen::Vector3d v_w =
          (q_ * exp_quaternion(omega_mid * (0.5 * dt_s))) * (0.5 * (v_i_prev + v_i_));
      const Eigen::Quaterniond q_pred = (q_ * exp_quaternion(omega_mid * dt_s)).normalized();
      const Eigen::Vector3d p_pred = p_ + v_w * dt_s;
      q_ = q_pred.slerp(alpha_, out.q_w_i_raw).normalized();
      p_ = position_mode_ == PositionFilterMode::kPredictive
               ? Eigen::Vector3d(p_pred + alpha_ * (out.p_w_i_raw - p_pred))
               : out.p_w_i_raw;
    }
  }
  omega_i_raw_prev_ = out.omega_i_raw;
  out.p_w_i = p_;
  out.q_w_i = q_;
  out.v_i = v_i_;
  out.omega_i = omega_i_;
}

}  // namespace frlio::flight
