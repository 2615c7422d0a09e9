// LiDAR-dropout behaviour (the paper's Fig. 5): drift across a window and time to re-converge.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "eval/types.hpp"

namespace frlio::eval {

struct DropoutOptions {
  TimeWindow window;               ///< absolute stamps of the dropout [start, end]
  double pre_window_s = 1.0;       ///< pre-dropout level = RMS error at the estimate's own
                                   ///< stamps in [start − this, start)
  double reconverge_factor = 2.0;  ///< re-converged at the first own stamp ≥ end with
                                   ///< error ≤ factor · pre-dropout level
  void validate() const;           ///< throws std::invalid_argument
};

/// Drift, max error and the trace are what a consumer sees: at every ground-truth stamp t, the
/// latest estimate output with stamp ≤ t (zero-order hold; a frozen output keeps its last pose)
/// minus the ground truth. The pre-dropout level and the re-convergence are taken at the
/// estimate's own stamps, so the output rate does not enter them.
struct DropoutResult {
  TimeWindow window;
  bool valid = false;
  std::string problem;          ///< why not valid (no estimate before the window, ...)
  double error_at_start_m = 0;  ///< |e(start)|
  double error_at_end_m = 0;    ///< |e(end)|
  double drift_m = 0;           ///< |e(end)| − |e(start)|
  Eigen::Vector3d drift_vector_m = Eigen::Vector3d::Zero();  ///< e(end) − e(start)
  double max_error_in_window_m = 0;                          ///< max |e(t)|, t in [start, end]
  double pre_level_m = 0;              ///< RMS |e| at own stamps over the pre-window
  std::optional<double> reconverge_s;  ///< first own stamp ≥ end with |e| ≤ factor·pre_level,
                                       ///< minus end
  /// Corrections (scan updates) after the return that the re-converged output stands on: the
  /// distinct anchor stamps > end up to its anchor. 0 = back before any new scan. Empty without
  /// the outputs' correction ages. A scan's correction cannot reach the output before the scan
  /// has ended and been processed, so "within 2 scans" is counted here, not as 0.2 s.
  std::optional<int> reconverge_corrections;
  /// Held error trace around the window (gt stamps in [start − 2 s, end + 3 s]) for plots.
  std::vector<int64_t> t_ns;
  std::vector<double> error_m;
};

/// `est_aligned` sorted by time, in the ground-truth world frame (alignment applied).
/// `corrections` (sorted by time, may be empty) give `reconverge_corrections`.
DropoutResult analyze_dropout(std::span<const PoseSample> est_aligned,
                              std::span<const PoseSample> gt, const DropoutOptions& options,
                              std::span<const CorrectionSample> corrections = {});

}  // namespace frlio::eval
