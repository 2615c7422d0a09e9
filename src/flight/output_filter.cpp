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
    initialised_ = true;
  } else {
    v_i_ = alpha_ * out.v_i_raw + (1.0 - alpha_) * v_i_;
    omega_i_ = alpha_ * out.omega_i_raw + (1.0 - alpha_) * omega_i_;
    if (mode_ == PoseFilterMode::kPaper) {
      q_ = q_.slerp(alpha_, out.q_w_i_raw).normalized();
      p_ = out.p_w_i_raw;
    } else {
      // Predict with the filtered body rates, then pull toward the raw pose: the filter only acts
      // on what the rates do not explain (noise, correction jumps), so steady motion has no lag.
      // Midpoint attitude for the position step (exact to O(dt³) on a steady turn).
      const Eigen::Vector3d v_w = (q_ * exp_quaternion(omega_i_ * (0.5 * dt_s))) * v_i_;
      const Eigen::Quaterniond q_pred = (q_ * exp_quaternion(omega_i_ * dt_s)).normalized();
      const Eigen::Vector3d p_pred = p_ + v_w * dt_s;
      q_ = q_pred.slerp(alpha_, out.q_w_i_raw).normalized();
      p_ = p_pred + alpha_ * (out.p_w_i_raw - p_pred);
    }
  }
  out.p_w_i = p_;
  out.q_w_i = q_;
  out.v_i = v_i_;
  out.omega_i = omega_i_;
}

}  // namespace frlio::flight
