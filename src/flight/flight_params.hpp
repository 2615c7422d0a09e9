// Parameters of the flight layer: IMU-rate propagation, output filtering, health thresholds.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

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

/// Whether the predictive pose filter also smooths the position (the paper's filter does not).
enum class PositionFilterMode {
  kRaw,         ///< position as propagated: each correction (a few mm) arrives as a 10 Hz step
  kPredictive,  ///< predicted with the filtered velocity, then pulled toward the raw by α: the
                ///< steps are smoothed over ~(1−α)/α samples (measured: +0.2 cm RPE(1 s))
};

/// How the body-velocity EMA sees motion.
enum class VelocityFilterMode {
  kPaper,  ///< y ← αx + (1−α)y on v_i (the paper: lags by (1−α)/α samples, ≈ 95 ms at 0.05)
  kPredictive,  ///< predict ȳ with the IMU's body acceleration, then EMA on the residual: the
                ///< same smoothing of correction jumps and noise, no lag on motion the IMU measures
};

struct FlightParams {
  PropagationMode propagation = PropagationMode::kIntegrated;
  /// single_step: once the anchor is older than this, the propagated state becomes the anchor.
  /// integrated: the sample buffer is folded into a new anchor (bounds memory and work).
  double chain_after_s = 0.5;
  /// EMA weight of the newest sample for body velocities (1 = pass-through); the paper's 0.05.
  double alpha = 0.05;
  PoseFilterMode pose_filter = PoseFilterMode::kPredictive;
  PositionFilterMode position_filter = PositionFilterMode::kRaw;
  VelocityFilterMode velocity_filter = VelocityFilterMode::kPredictive;
  /// A correction more than this (state time) after the previous one — a LiDAR dropout, not a
  /// busy mapping thread, whose corrections still come 0.1 s apart — is passed through unfiltered
  /// (the filters restart there and the reset counter is bumped), so the output is back on the
  /// estimator's state at the first scan instead of converging over ~(1−α)/α samples. 0 = never.
  double snap_after_gap_s = 0.5;
  /// A correction older than this makes the output `imu_only` (≈ 2.5 scan periods at 10 Hz).
  double corrected_max_age_s = 0.25;
  /// Outputs in the gravity-aligned frame: the map frame rotated by flight::level_rotation of the
  /// estimated gravity (flight/level_frame.hpp). false: the map frame, as init levelled it. The
  /// scan_rate baseline publishes in the map frame either way, as FAST-LIO does.
  bool level_output = true;
  /// IMU-only for longer than this: output flagged `invalid` (kept continuous, but untrusted;
  /// PX4 gets NaN). 2 s covers the paper's 1.5 s dropout; the simulated dead reckoning drifts at
  /// most 0.04 m by then (docs/RESULTS.md, dropout drift growth).
  double imu_only_horizon_s = 2.0;
  /// An anchor that moves the output by more than this bumps the reset counter (a discontinuity).
  double reset_jump_m = 0.5;
  double reset_jump_rad = 0.1;
  /// Gyro / accelerometer white-noise variances used to grow the twist covariance (per sample).
  /// Not config keys: the runtime copies the estimator's mapping.gyr_cov / acc_cov.
  double gyr_cov = 0.1;
  double acc_cov = 0.1;

  /// Throws std::invalid_argument naming the first bad key and the reason.
  void validate() const {
    const std::vector<std::string> found = problems();
    if (!found.empty()) throw std::invalid_argument(found.front());
  }

  /// Every problem, each "flight.key: reason" (empty = valid).
  [[nodiscard]] std::vector<std::string> problems() const {
    std::vector<std::string> out;
    auto check = [&out](bool ok, const char* key, const char* why) {
      if (!ok) out.push_back(std::string("flight.") + key + ": " + why);
    };
    auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    check(
        propagation == PropagationMode::kSingleStep || propagation == PropagationMode::kIntegrated,
        "propagation", "unknown mode");
    check(positive(chain_after_s), "chain_after_s", "must be > 0");
    check(std::isfinite(alpha) && alpha > 0.0 && alpha <= 1.0, "alpha", "must be in (0, 1]");
    check(pose_filter == PoseFilterMode::kPaper || pose_filter == PoseFilterMode::kPredictive,
          "pose_filter", "unknown mode");
    check(position_filter == PositionFilterMode::kRaw ||
              position_filter == PositionFilterMode::kPredictive,
          "position_filter", "unknown mode");
    check(velocity_filter == VelocityFilterMode::kPaper ||
              velocity_filter == VelocityFilterMode::kPredictive,
          "velocity_filter", "unknown mode");
    check(std::isfinite(snap_after_gap_s) && snap_after_gap_s >= 0.0, "snap_after_gap_s",
          "must be >= 0 (0 = never)");
    check(positive(corrected_max_age_s), "corrected_max_age_s", "must be > 0");
    check(positive(imu_only_horizon_s), "imu_only_horizon_s", "must be > 0");
    check(positive(reset_jump_m), "reset_jump_m", "must be > 0");
    check(positive(reset_jump_rad), "reset_jump_rad", "must be > 0");
    check(std::isfinite(gyr_cov) && gyr_cov >= 0.0 && std::isfinite(acc_cov) && acc_cov >= 0.0,
          "gyr_cov/acc_cov", "must be >= 0");
    return out;
  }
};

/// First-order EMA cutoff: f_c = f_s / (2π) · ln(1 / (1 − α)) Hz (α = 1: no filtering, infinite).
[[nodiscard]] inline double ema_cutoff_hz(double alpha, double sample_rate_hz) {
  if (alpha >= 1.0) return INFINITY;
  return sample_rate_hz / (2.0 * M_PI) * std::log(1.0 / (1.0 - alpha));
}

}  // namespace frlio::flight
