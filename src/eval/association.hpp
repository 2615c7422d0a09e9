// Ground-truth interpolation (linear position, SLERP rotation) and timestamp association.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "eval/types.hpp"

namespace frlio::eval {

struct AssociationOptions {
  /// Largest allowed spacing of the two ground-truth samples bracketing an estimate stamp.
  int64_t max_gap_ns = 100'000'000;
  /// Added to every estimate stamp before lookup (t_gt = t_est + offset).
  int64_t time_offset_ns = 0;
  /// Fixed extrinsic T_e_b: pose of the ground-truth body b in the estimate frame e. When set,
  /// estimate poses T_w_e become T_w_b = T_w_e · T_e_b before comparison.
  std::optional<Eigen::Isometry3d> T_est_gt;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Pairs of estimate and ground truth at the same time.
struct Association {
  std::vector<size_t> est_index;  ///< index into the estimate's poses
  std::vector<PoseSample> est;    ///< estimate pose (extrinsic applied), stamp = t_est + offset
  std::vector<PoseSample> gt;     ///< ground truth interpolated at that stamp
  size_t dropped_outside = 0;     ///< estimate stamps before the first / after the last gt pose
  size_t dropped_gap = 0;         ///< bracketing gt poses further apart than max_gap_ns
};

/// Ground truth at t_ns: p linear, q SLERP between the bracketing samples (gt sorted by time).
/// nullopt when t_ns is outside [first, last] or the bracketing gap exceeds max_gap_ns.
/// `outside` (optional) tells which of the two happened.
std::optional<PoseSample> interpolate_pose(std::span<const PoseSample> gt, int64_t t_ns,
                                           int64_t max_gap_ns, bool* outside = nullptr);

/// Linear interpolation of a 3-vector series sampled at t (sorted); same nullopt rules.
std::optional<Eigen::Vector3d> interpolate_vector(std::span<const int64_t> t_ns,
                                                  std::span<const Eigen::Vector3d> values,
                                                  int64_t query_ns, int64_t max_gap_ns);

/// Associates every estimate pose with interpolated ground truth.
Association associate(std::span<const PoseSample> est, std::span<const PoseSample> gt,
                      const AssociationOptions& options);

/// Estimate pose T_w_e moved to the ground-truth body: T_w_b = T_w_e · T_e_b.
PoseSample apply_extrinsic(const PoseSample& pose_w_e, const Eigen::Isometry3d& T_e_b);

/// Applies a rigid transform T_a_b to poses expressed in b: T_a_x = T_a_b · T_b_x.
std::vector<PoseSample> transform_poses(std::span<const PoseSample> poses,
                                        const Eigen::Matrix3d& R_a_b, const Eigen::Vector3d& t_a_b);

}  // namespace frlio::eval
