// IMU-rate odometry from the latest IESKF-corrected state (the anchor): the paper's forward
// propagation (eqs. 1-4, chaining, anchor timestamp guard) and our integrated mode.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>

#include "core/imu_model.hpp"
#include "core/nav_state.hpp"
#include "core/sensor_types.hpp"
#include "flight/flight_output.hpp"
#include "flight/flight_params.hpp"
#include "flight/output_filter.hpp"

namespace frlio::flight {

/// What set_anchor() did with a corrected state.
struct AnchorDecision {
  bool pose_taken = false;  ///< p, v, R, t overwritten (false: older than the current anchor)
  bool reset = false;       ///< the output jumped by more than the reset thresholds
};

/// Counters for the run report.
struct PropagatorCounters {
  uint64_t imu_samples = 0;
  uint64_t outputs = 0;
  uint64_t dropped_before_anchor = 0;  ///< samples before the first anchor (no output possible)
  uint64_t dropped_out_of_order = 0;   ///< stamp not after the previous sample's
  uint64_t dropped_non_finite = 0;     ///< NaN/Inf sample values
  uint64_t anchors_taken = 0;
  uint64_t anchors_guarded = 0;  ///< older than the current anchor: only biases/gravity taken
  uint64_t chains = 0;           ///< anchor replaced by the propagated state
  /// Outputs by health, indexed by the Health code (0 corrected, 1 imu_only, 2 invalid,
  /// 3 degraded).
  std::array<uint64_t, 4> outputs_by_health{};
};

/// Not thread-safe: the runtime owns one per IMU thread and hands anchors over to it.
class ForwardPropagator {
 public:
  /// `noise` is the estimator's IMU noise (the same model grows the covariance here).
  ForwardPropagator(const FlightParams& params, const core::ImuNoiseParams& noise);

  /// Offers a new IESKF-corrected state with its covariance and the estimator's accelerometer
  /// normalisation. Guard: a state not newer than the current anchor never overwrites pose,
  /// velocity or time; biases and gravity are always refreshed.
  /// `degraded`: the correction's registration was degenerate (core::ScanStatus::kDegraded); the
  /// outputs anchored on it are then Health::kDegraded instead of kCorrected.
  AnchorDecision set_anchor(const core::NavState& corrected, const core::StateMatrix& covariance,
                            const core::AccelNormaliser& normaliser, bool degraded = false);

  /// One IMU sample (raw units). Returns the output at the sample's time, or nothing before the
  /// first anchor / for a sample that is not after the previous one / for a non-finite sample.
  std::optional<FlightOutput> on_imu(const core::ImuSample& sample);

  /// Forgets the anchor (e.g. estimator re-initialised); the next anchor counts as a reset.
  void reset();

  [[nodiscard]] bool has_anchor() const { return has_anchor_; }
  [[nodiscard]] const core::NavState& anchor() const { return anchor_; }
  [[nodiscard]] const PropagatorCounters& counters() const { return counters_; }
  [[nodiscard]] uint32_t reset_counter() const { return reset_counter_; }

 private:
  void reintegrate_from_anchor();
  void step_integrated(const core::ImuSample& prev, const core::ImuSample& cur);
  FlightOutput make_output(const core::ImuSample& sample, const core::NavState& x,
                           const core::StateMatrix& P);
  void count_output(const FlightOutput& out);

  FlightParams params_;
  core::ImuNoiseParams noise_;
  core::AccelNormaliser normaliser_;
  bool has_anchor_ = false;
  bool anchor_degraded_ = false;  ///< the anchor's registration was degenerate
  bool pending_reset_ = false;
  core::NavState anchor_;
  core::StateMatrix anchor_P_ = core::StateMatrix::Zero();
  int64_t last_correction_ns_ = 0;  ///< state time of the last correction taken
  // Integrated mode: the state propagated to the newest sample, and the samples since the anchor
  // (the first one at or before the anchor time).
  core::NavState current_;
  core::StateMatrix current_P_ = core::StateMatrix::Zero();
  std::deque<core::ImuSample> buffer_;
  std::optional<core::ImuSample> last_sample_;
  std::optional<FlightOutput> last_output_;
  OutputFilter filter_;
  uint32_t reset_counter_ = 0;
  PropagatorCounters counters_;
};

}  // namespace frlio::flight
