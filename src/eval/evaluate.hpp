// One call to evaluate estimates against ground truth with the paper's protocol (§6).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "eval/alignment.hpp"
#include "eval/association.hpp"
#include "eval/dropout.hpp"
#include "eval/interval_stats.hpp"
#include "eval/savitzky_golay.hpp"
#include "eval/trajectory_metrics.hpp"
#include "eval/types.hpp"
#include "eval/velocity_metrics.hpp"

namespace frlio::eval {

struct EvalConfig {
  AssociationOptions association;
  AlignMode align = AlignMode::kOnsetWindow;
  double align_window_s = 5.0;  ///< paper: first 5 s after motion onset
  OnsetOptions onset;
  std::vector<double> rpe_deltas_s = {1.0};
  double rpe_tolerance_s = -1.0;  ///< see RpeOptions::tolerance_s
  bool rpe_all_pairs = false;
  SavitzkyGolayOptions savgol;  ///< mocap velocity (21 taps, order 3)
  std::vector<DropoutOptions> dropouts;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// How an estimate was aligned.
struct AlignmentInfo {
  AlignMode mode = AlignMode::kNone;
  TimeWindow window;         ///< pairs used (onset mode)
  RigidAlignment transform;  ///< T_gt_est applied to the estimate
};

struct EstimateResult {
  std::string label;
  size_t poses = 0;
  size_t associated = 0;
  size_t dropped_outside = 0;
  size_t dropped_gap = 0;
  AlignmentInfo alignment;
  AteResult ate;
  /// Onset alignment only: the ATE RMSE after aligning over the whole overlap instead. Not the
  /// paper's metric; it shows how much of the ATE the 5 s window's fit of the frame carries.
  std::optional<double> ate_rmse_whole_alignment_m;
  /// Roll/pitch error against gravity on the unaligned poses (compute_tilt_deg).
  ErrorStats tilt_deg;
  std::vector<RpeResult> rpe;
  std::optional<VelocityResult> velocity_vs_mocap;
  std::optional<VelocityResult> velocity_vs_sim;
  std::optional<FilterNoiseResult> filter_noise;
  IntervalStats header_intervals;
  std::optional<IntervalStats> receive_intervals;
  std::vector<DropoutResult> dropouts;
  std::vector<PoseSample> aligned;  ///< all estimate poses with the alignment applied (plots)
  std::vector<std::string> warnings;
};

struct EvalReport {
  MotionOnset onset;
  size_t gt_poses = 0;
  TimeWindow gt_span;
  std::vector<VelocitySample> gt_body_velocity;  ///< mocap SG velocity at gt stamps
  std::vector<EstimateResult> estimates;
  std::vector<std::string> warnings;
};

/// Evaluates each estimate against the ground truth. Data problems (no overlap, degenerate
/// alignment, no onset) become warnings in the report; caller bugs (bad config, unsorted ground
/// truth) throw std::invalid_argument.
EvalReport evaluate(const GroundTruth& gt, std::span<const Estimate> estimates,
                    const EvalConfig& config);

}  // namespace frlio::eval
