// ForwardPropagator: anchor handling (guard, chaining), both propagation modes, covariance and
// health of every output.
#include "flight/forward_propagator.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "core/so3.hpp"
#include "flight/level_frame.hpp"

namespace frlio::flight {

std::string_view to_string(Health health) {
  switch (health) {
    case Health::kCorrected:
      return "corrected";
    case Health::kDegraded:
      return "degraded";
    case Health::kImuOnly:
      return "imu_only";
    case Health::kInvalid:
      return "invalid";
  }
  return "invalid";
}

namespace {

constexpr double kNsToS = 1e-9;

bool finite_sample(const core::ImuSample& s) {
  return s.gyro_rad_s.allFinite() && s.acc_raw.allFinite();
}

bool finite_state(const core::NavState& x) {
  return x.p_w_i.allFinite() && x.R_w_i.allFinite() && x.v_w.allFinite() && x.b_g.allFinite() &&
         x.b_a.allFinite() && x.g_w.allFinite();
}

}  // namespace

ForwardPropagator::ForwardPropagator(const FlightParams& params, const core::ImuNoiseParams& noise)
    : params_(params),
      noise_(noise),
      filter_(params.alpha, params.pose_filter, params.velocity_filter, params.position_filter) {
  params_.validate();
}

void ForwardPropagator::reset() {
  has_anchor_ = false;
  pending_reset_ = true;
  buffer_.clear();
  filter_.reset();
}

AnchorDecision ForwardPropagator::set_anchor(const core::NavState& corrected,
                                             const core::StateMatrix& covariance,
                                             const core::AccelNormaliser& normaliser,
                                             bool degraded) {
  AnchorDecision decision;
  if (!finite_state(corrected) || !covariance.allFinite()) return decision;
  normaliser_ = normaliser;
  if (has_anchor_ && corrected.t_ns <= anchor_.t_ns) {
    // Guard: an older result may not move the output back in time; its biases and gravity are
    // still the newest estimate (they do not depend on the time index).
    anchor_.b_g = corrected.b_g;
    anchor_.b_a = corrected.b_a;
    anchor_.g_w = corrected.g_w;
    current_.b_g = corrected.b_g;
    current_.b_a = corrected.b_a;
    current_.g_w = corrected.g_w;
    ++counters_.anchors_guarded;
    return decision;
  }
  const bool had_anchor = has_anchor_;
  const int64_t previous_correction_ns = last_correction_ns_;
  const core::NavState before = current_;
  anchor_ = corrected;
  anchor_P_ = covariance;
  anchor_degraded_ = degraded;
  has_anchor_ = true;
  last_correction_ns_ = corrected.t_ns;
  decision.pose_taken = true;
  ++counters_.anchors_taken;

  if (params_.propagation == PropagationMode::kIntegrated) {
    reintegrate_from_anchor();
  } else {
    current_ = anchor_;
    current_P_ = anchor_P_;
  }
  // A discontinuity: compare with what was being output just before, at the same time.
  if (pending_reset_) {
    decision.reset = true;
  } else if (had_anchor && params_.snap_after_gap_s > 0.0 &&
             (corrected.t_ns - previous_correction_ns) * kNsToS > params_.snap_after_gap_s) {
    // The first correction after dead reckoning: pass it through instead of smoothing it in, so
    // the output is back on the estimator at this scan; a consumer sees the jump as a reset.
    decision.reset = true;
  } else if (had_anchor && params_.propagation == PropagationMode::kIntegrated &&
             before.t_ns == current_.t_ns) {
    const double jump_m = (before.p_w_i - current_.p_w_i).norm();
    const double jump_rad = core::so3::log(before.R_w_i.transpose() * current_.R_w_i).norm();
    decision.reset = jump_m > params_.reset_jump_m || jump_rad > params_.reset_jump_rad;
  } else if (had_anchor && params_.propagation == PropagationMode::kSingleStep) {
    const double jump_m = (before.p_w_i - anchor_.p_w_i).norm() -
                          before.v_w.norm() * std::abs((anchor_.t_ns - before.t_ns) * kNsToS);
    decision.reset = jump_m > params_.reset_jump_m;
  }
  if (decision.reset) {
    ++reset_counter_;
    filter_.reset();
  }
  pending_reset_ = false;
  return decision;
}

void ForwardPropagator::reintegrate_from_anchor() {
  // Keep the last sample at or before the anchor (the midpoint of the straddling interval needs
  // it) and everything after; integrate the buffered samples from the anchor onward.
  while (buffer_.size() >= 2 && buffer_[1].t_ns <= anchor_.t_ns) buffer_.pop_front();
  current_ = anchor_;
  current_P_ = anchor_P_;
  for (std::size_t k = 1; k < buffer_.size(); ++k) {
    if (buffer_[k].t_ns > current_.t_ns) step_integrated(buffer_[k - 1], buffer_[k]);
  }
}

void ForwardPropagator::step_integrated(const core::ImuSample& prev, const core::ImuSample& cur) {
  // From the propagated state's time: normally prev.t_ns <= current_.t_ns; after a gap (no
  // sample between the anchor and `prev`) the midpoint input is held over the whole interval.
  const double dt_s = (cur.t_ns - current_.t_ns) * kNsToS;
  if (dt_s <= 0.0) return;
  const core::ImuInput u = core::midpoint_input(prev, cur, normaliser_);
  core::propagate_with_covariance(current_, current_P_, u, dt_s, noise_);
  current_.t_ns = cur.t_ns;  // exact sample time (no rounding drift)
}

std::optional<FlightOutput> ForwardPropagator::on_imu(const core::ImuSample& sample) {
  ++counters_.imu_samples;
  if (!finite_sample(sample)) {
    ++counters_.dropped_non_finite;
    return std::nullopt;
  }
  if (last_sample_ && sample.t_ns <= last_sample_->t_ns) {
    ++counters_.dropped_out_of_order;
    return std::nullopt;
  }
  const std::optional<core::ImuSample> prev = last_sample_;
  last_sample_ = sample;
  buffer_.push_back(sample);
  if (!has_anchor_) {
    while (buffer_.size() > 2 && buffer_.back().t_ns - buffer_[1].t_ns >
                                     static_cast<int64_t>(params_.chain_after_s * 1e9)) {
      buffer_.pop_front();  // bounded while waiting for the first anchor
    }
    ++counters_.dropped_before_anchor;
    return std::nullopt;
  }
  if (sample.t_ns <= anchor_.t_ns) return std::nullopt;  // anchor is newer than this sample

  const double age_s = (sample.t_ns - anchor_.t_ns) * kNsToS;
  core::NavState x;
  core::StateMatrix P;
  if (params_.propagation == PropagationMode::kIntegrated) {
    step_integrated(prev ? *prev : sample, sample);  // no earlier sample: hold this one
    x = current_;
    P = current_P_;
    if (age_s > params_.chain_after_s) {
      // Fold the integrated samples into the anchor: bounded buffer, nothing changes in output.
      anchor_.t_ns = x.t_ns;
      anchor_.p_w_i = x.p_w_i;
      anchor_.v_w = x.v_w;
      anchor_.R_w_i = x.R_w_i;
      anchor_P_ = P;
      while (buffer_.size() > 1) buffer_.pop_front();
      ++counters_.chains;
    }
  } else {
    // The paper's eqs. 1-4: the current sample held constant over Δt since the anchor.
    const core::ImuInput u{sample.gyro_rad_s, normaliser_.to_m_s2(sample.acc_raw)};
    x = core::integrate(anchor_, u, age_s);
    x.t_ns = sample.t_ns;
    const core::PropagationJacobians J = core::propagation_jacobians(anchor_, u, age_s);
    P = core::propagate_covariance(anchor_P_, J, core::process_noise(noise_, age_s));
    current_ = x;
    current_P_ = P;
    while (buffer_.size() > 1) buffer_.pop_front();
    if (age_s > params_.chain_after_s) {  // eq. 9: the propagated state becomes the anchor
      anchor_.t_ns = x.t_ns;
      anchor_.p_w_i = x.p_w_i;
      anchor_.v_w = x.v_w;
      anchor_.R_w_i = x.R_w_i;
      anchor_P_ = P;
      ++counters_.chains;
    }
  }
  if (!finite_state(x) || !P.allFinite()) {
    // Never NaN out: repeat the last good output flagged invalid.
    if (!last_output_) return std::nullopt;
    FlightOutput out = *last_output_;
    out.t_ns = sample.t_ns;
    out.health = Health::kInvalid;
    last_output_ = out;
    count_output(out);
    return out;
  }
  FlightOutput out = make_output(sample, x, P);
  last_output_ = out;
  count_output(out);
  return out;
}

void ForwardPropagator::count_output(const FlightOutput& out) {
  ++counters_.outputs;
  const auto code = static_cast<std::size_t>(out.health);
  if (code < counters_.outputs_by_health.size()) ++counters_.outputs_by_health[code];
}

FlightOutput ForwardPropagator::make_output(const core::ImuSample& sample, const core::NavState& x,
                                            const core::StateMatrix& P) {
  FlightOutput out;
  out.t_ns = sample.t_ns;
  const Eigen::Matrix3d R = core::so3::normalise(x.R_w_i);
  // World = map rotated to the estimated gravity; body-frame values are the same in both.
  const Eigen::Matrix3d W =
      params_.level_output ? level_rotation(x.g_w) : Eigen::Matrix3d::Identity();
  out.p_w_i_raw = W * x.p_w_i;
  out.q_w_i_raw = Eigen::Quaterniond(W * R).normalized();
  out.v_w_raw = W * x.v_w;
  out.v_i_raw = R.transpose() * x.v_w;
  out.omega_i_raw = sample.gyro_rad_s - x.b_g;
  out.a_i_raw = normaliser_.to_m_s2(sample.acc_raw) - x.b_a + R.transpose() * x.g_w;

  // Pose covariance: position, and the right-perturbation attitude error rotated to world:
  // J = diag(W, W R) on the (p, R) block (the only columns it touches).
  Eigen::Matrix<double, 6, 6> J_pose = Eigen::Matrix<double, 6, 6>::Identity();
  J_pose.block<3, 3>(0, 0) = W;
  J_pose.block<3, 3>(3, 3) = W * R;
  static_assert(core::kIdxP == 0 && core::kIdxR == 3, "p, R expected at 0-5");
  out.pose_covariance.noalias() = J_pose * P.topLeftCorner<6, 6>() * J_pose.transpose();
  // Twist covariance: δv_i = Rᵀδv + [v_i]× δθ, δω = −δb_g + gyro white noise; J touches only the
  // R, v, b_g columns, so it is applied to that 9×9 block of P.
  constexpr int kCols[3] = {core::kIdxR, core::kIdxV, core::kIdxBg};
  Eigen::Matrix<double, 9, 9> S;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) S.block<3, 3>(3 * a, 3 * b) = P.block<3, 3>(kCols[a], kCols[b]);
  Eigen::Matrix<double, 6, 9> J_twist = Eigen::Matrix<double, 6, 9>::Zero();
  J_twist.block<3, 3>(0, 0) = core::so3::hat(out.v_i_raw);
  J_twist.block<3, 3>(0, 3) = R.transpose();
  J_twist.block<3, 3>(3, 6) = -Eigen::Matrix3d::Identity();
  out.twist_covariance.noalias() = J_twist * S * J_twist.transpose();
  out.twist_covariance.block<3, 3>(3, 3) += params_.gyr_cov * Eigen::Matrix3d::Identity();

  // Health from the age of the last correction.
  out.correction_age_s = (sample.t_ns - last_correction_ns_) * kNsToS;
  out.reset_counter = reset_counter_;
  if (out.correction_age_s <= params_.corrected_max_age_s) {
    out.health = anchor_degraded_ ? Health::kDegraded : Health::kCorrected;
  } else {
    out.imu_only_since_ns =
        last_correction_ns_ + static_cast<int64_t>(params_.corrected_max_age_s * 1e9);
    out.health =
        out.correction_age_s > params_.imu_only_horizon_s ? Health::kInvalid : Health::kImuOnly;
  }
  const double dt_s = last_output_ ? (sample.t_ns - last_output_->t_ns) * kNsToS : 0.0;
  filter_.apply(out, dt_s);
  return out;
}

}  // namespace frlio::flight
