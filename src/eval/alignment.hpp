// Rigid SE(3) alignment (Umeyama without scale) and the paper's motion-onset alignment window.
#pragma once

#include <span>
#include <string>

#include "eval/types.hpp"

namespace frlio::eval {

/// Least-squares rigid transform: argmin_{R,t} Σ ||dst_k − (R src_k + t)||² (Umeyama 1991, s = 1).
struct RigidAlignment {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  size_t count = 0;
  /// false when fewer than 3 points or the points are (nearly) collinear: the rotation about the
  /// line is then not determined by the data (σ₂/σ₁ of the cross-covariance below 1e-6).
  bool well_conditioned = false;
  std::string problem;  ///< why not well conditioned (empty otherwise)
  /// RMS distance of the dst points from their mean along each principal axis, largest first.
  /// The second one bounds how well the rotation is determined: noise e over a spread s tilts
  /// the fit by about e / (s √n), and errors correlated with position by far more.
  Eigen::Vector3d dst_spread_m = Eigen::Vector3d::Zero();
};

RigidAlignment align_rigid(std::span<const Eigen::Vector3d> src,
                           std::span<const Eigen::Vector3d> dst);

struct OnsetOptions {
  double speed_threshold_mps = 0.1;  ///< paper: GT speed > 0.1 m/s ...
  double sustain_s = 0.3;            ///< ... sustained for 0.3 s
  void validate() const;
};

struct MotionOnset {
  bool found = false;
  int64_t t_ns = 0;  ///< first sample of the first run above threshold lasting ≥ sustain_s
};

/// Motion onset from a speed series: the first t_k such that speed > threshold at every sample in
/// [t_k, t_m] with t_m − t_k ≥ sustain_s (samples with NaN speed break a run).
MotionOnset detect_motion_onset(std::span<const int64_t> t_ns, std::span<const double> speed_mps,
                                const OnsetOptions& options);

enum class AlignMode {
  kOnsetWindow,  ///< paper protocol: pairs in [onset, onset + window]
  kWhole,        ///< all associated pairs (evo_ape -a)
  kNone,         ///< identity
};

/// Parses "onset" | "whole" | "none"; throws std::invalid_argument otherwise.
AlignMode parse_align_mode(const std::string& text);
const char* to_string(AlignMode mode);

}  // namespace frlio::eval
