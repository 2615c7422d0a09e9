// Absolute and relative trajectory errors, defined as evo's APE and RPE (see docs/eval.md).
#pragma once

#include <span>
#include <vector>

#include "eval/types.hpp"

namespace frlio::eval {

/// ATE = evo APE on the full relative pose E_k = Q_k⁻¹ P_k (Q ground truth, P aligned estimate):
/// translation error ||trans(E_k)|| = ||p_est − p_gt|| (m), rotation error = angle(rot(E_k)) (deg).
struct AteResult {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<int64_t> t_ns;
  std::vector<double> translation_error_m;
  std::vector<double> rotation_error_deg;
};

/// `est` (aligned) and `gt` are associated pairs of equal length.
AteResult compute_ate(std::span<const PoseSample> est, std::span<const PoseSample> gt);

struct RpeOptions {
  double delta_s = 1.0;  ///< Δ of time between the two poses of a pair
  /// A pair (i, j) uses the j whose stamp is closest to t_i + Δ, kept when |t_j − t_i − Δ| ≤ tol.
  /// Negative: half the median sample interval of the estimate (the closest sample is always
  /// that near unless there is a gap or the trajectory ends), so pairs never silently shrink Δ.
  double tolerance_s = -1.0;
  /// false: consecutive, non-overlapping pairs (evo's default; next i = j). true: every i (evo
  /// --all_pairs).
  bool all_pairs = false;
  void validate() const;
};

/// RPE = evo RPE: E_ij = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j); translation ||trans(E_ij)|| (m), rotation
/// angle(rot(E_ij)) (deg). Invariant to any rigid alignment of P.
struct RpeResult {
  double delta_s = 0;
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<int64_t> t_ns;  ///< stamp of the pair's first pose
  std::vector<double> translation_error_m;
  std::vector<double> rotation_error_deg;
};

RpeResult compute_rpe(std::span<const PoseSample> est, std::span<const PoseSample> gt,
                      const RpeOptions& options);

/// Tilt against gravity: for each pair, the angle between the estimate's and the ground truth's
/// world z axes seen from the body, acos((R_estᵀ e_z)·(R_gtᵀ e_z)) in degrees. Needs no alignment
/// and ignores heading (a yaw offset between the world frames gives 0), so on unaligned poses it
/// is the roll/pitch error a flight controller sees, provided the ground-truth world is z up.
ErrorStats compute_tilt_deg(std::span<const PoseSample> est, std::span<const PoseSample> gt);

/// Rotation angle of q in degrees, in [0, 180].
double rotation_angle_deg(const Eigen::Quaterniond& q);

}  // namespace frlio::eval
