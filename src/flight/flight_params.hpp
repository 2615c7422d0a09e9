// Parameters of the flight layer: IMU-rate propagation, output filtering, health thresholds.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace frlio::flight {

/// How outputs between anchors are produced.
enum class PropagationMode {
  kSingleStep,  ///< the paper's eqs. 1-4: the current sample held over the whole Δt since the
                ///< anchor
  kIntegrated,  ///< every IMU sample since the anchor integrated with the estimator's IMU model
};

/// How the orientation/position output filter predicts between samples.
enum class PoseFilterMode {
  kPaper,       ///< q̄ = SLERP(q̄_prev, q, α) as in the paper; position unfiltered
  kPredictive,  ///< predict q̄, p̄ with the filtered rates, then SLERP/lerp toward q, p by α (no lag
                ///< in steady motion; position and orientation filtered alike, so they stay
                ///< consistent)
};

struct FlightParams {
  PropagationMode mode = PropagationMode::kIntegrated;
  /// single_step: once the anchor is older than this, the propagated state becomes the anchor.
  /// integrated: the sample buffer is folded into a new anchor (bounds memory and work).
  double chain_after_s = 0.5;
  /// EMA weight of the newest sample for body velocities (1 = pass-through); the paper's 0.05.
  double alpha = 0.05;
  PoseFilterMode pose_filter = PoseFilterMode::kPredictive;
  /// A correction older than this makes the output `imu_only` (≈ 2.5 scan periods at 10 Hz).
  double corrected_max_age_s = 0.25;
  /// IMU-only for longer than this: output flagged `invalid` (kept continuous, but untrusted).
  double imu_only_horizon_s = 2.0;
  /// An anchor that moves the output by more than this bumps the reset counter (a discontinuity).
  double reset_jump_m = 0.5;
  double reset_jump_rad = 0.1;
  /// Gyro / accelerometer white-noise variances used to grow the twist covariance (per sample).
  double gyr_cov = 0.1;
  double acc_cov = 0.1;

  /// Throws std::invalid_argument naming the key and the reason.
  void validate() const {
    auto fail = [](const std::string& key, const std::string& why) {
      throw std::invalid_argument("flight." + key + ": " + why);
    };
    if (!(chain_after_s > 0.0) || !std::isfinite(chain_after_s))
      fail("chain_after_s", "must be > 0");
    if (!(alpha > 0.0 && alpha <= 1.0)) fail("alpha", "must be in (0, 1]");
    if (!(corrected_max_age_s > 0.0)) fail("corrected_max_age_s", "must be > 0");
    if (!(imu_only_horizon_s > 0.0)) fail("imu_only_horizon_s", "must be > 0");
    if (!(reset_jump_m > 0.0)) fail("reset_jump_m", "must be > 0");
    if (!(reset_jump_rad > 0.0)) fail("reset_jump_rad", "must be > 0");
    if (!(gyr_cov >= 0.0) || !(acc_cov >= 0.0)) fail("gyr_cov/acc_cov", "must be >= 0");
  }
};

/// First-order EMA cutoff: f_c = f_s / (2π) · ln(1 / (1 − α)) Hz (α = 1: no filtering, infinite).
[[nodiscard]] inline double ema_cutoff_hz(double alpha, double sample_rate_hz) {
  if (alpha >= 1.0) return INFINITY;
  return sample_rate_hz / (2.0 * M_PI) * std::log(1.0 / (1.0 - alpha));
}

}  // namespace frlio::flight
