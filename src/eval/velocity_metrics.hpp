// Body-frame velocity accuracy (vs mocap Savitzky–Golay or simulator truth) and filter noise.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "eval/savitzky_golay.hpp"
#include "eval/types.hpp"

namespace frlio::eval {

/// Reference body velocity from mocap: v_w = SG derivative of p_w_b, then v_b = R_w_bᵀ v_w.
/// Returned at the ground-truth stamps (NaN where the SG window is invalid).
std::vector<VelocitySample> mocap_body_velocity(std::span<const PoseSample> gt,
                                                const SavitzkyGolayOptions& options);

/// Per-axis comparison of estimated body velocity with a reference, both in the body frame.
struct VelocityResult {
  std::string reference;                                     ///< "mocap-savgol" | "simulator"
  size_t count = 0;                                          ///< samples compared
  Eigen::Vector3d rmse_mps = Eigen::Vector3d::Zero();        ///< sqrt(mean((v_est − v_ref)²))
  Eigen::Vector3d mean_error_mps = Eigen::Vector3d::Zero();  ///< mean(v_est − v_ref)
  Eigen::Vector3d est_peak_to_peak_mps = Eigen::Vector3d::Zero();  ///< max − min of v_est
  Eigen::Vector3d ref_peak_to_peak_mps = Eigen::Vector3d::Zero();  ///< max − min of v_ref
  std::vector<int64_t> t_ns;
  std::vector<Eigen::Vector3d> v_est;
  std::vector<Eigen::Vector3d> v_ref;
};

/// Reference linearly interpolated at each estimate stamp (+offset); stamps outside the reference
/// or across a gap > max_gap_ns are skipped.
VelocityResult compare_velocity(std::span<const VelocitySample> est,
                                std::span<const VelocitySample> reference, int64_t time_offset_ns,
                                int64_t max_gap_ns, std::string reference_name);

/// High-frequency content removed by the output filter: σ(v_raw − v_filtered) per axis, from
/// samples with equal stamps (the same output message carries both), and peak-to-peak of each.
struct FilterNoiseResult {
  size_t count = 0;
  Eigen::Vector3d removed_std_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d raw_peak_to_peak_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d filtered_peak_to_peak_mps = Eigen::Vector3d::Zero();
};

FilterNoiseResult filter_noise(std::span<const VelocitySample> filtered,
                               std::span<const VelocitySample> raw);

/// max − min per axis (NaN components skipped; zero when empty).
Eigen::Vector3d peak_to_peak(std::span<const Eigen::Vector3d> values);

}  // namespace frlio::eval
