// Umeyama rigid alignment and motion onset (see alignment.hpp).
#include "eval/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace frlio::eval {

RigidAlignment align_rigid(std::span<const Eigen::Vector3d> src,
                           std::span<const Eigen::Vector3d> dst) {
  if (src.size() != dst.size())
    throw std::invalid_argument("align_rigid: src and dst sizes differ");
  RigidAlignment out;
  out.count = src.size();
  if (src.empty()) {
    out.problem = "no points";
    return out;
  }
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d mean_src = Eigen::Vector3d::Zero(), mean_dst = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < src.size(); ++k) {
    mean_src += src[k];
    mean_dst += dst[k];
  }
  mean_src /= n;
  mean_dst /= n;
  // Cross-covariance Σ = 1/n Σ (d − μd)(s − μs)ᵀ; R = U S Vᵀ with S fixing a reflection.
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < src.size(); ++k) {
    sigma += (dst[k] - mean_dst) * (src[k] - mean_src).transpose();
  }
  sigma /= n;
  Eigen::Matrix3d dst_cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& d : dst) dst_cov += (d - mean_dst) * (d - mean_dst).transpose();
  const Eigen::Vector3d dst_var =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(dst_cov / n, Eigen::EigenvaluesOnly)
          .eigenvalues();  // ascending
  for (int i = 0; i < 3; ++i) out.dst_spread_m(i) = std::sqrt(std::max(dst_var(2 - i), 0.0));
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  out.R = svd.matrixU() * S * svd.matrixV().transpose();
  out.t = mean_dst - out.R * mean_src;
  const Eigen::Vector3d sv = svd.singularValues();
  if (src.size() < 3) {
    out.problem = "fewer than 3 points";
  } else if (!(sv(0) > 0) || sv(1) / sv(0) < 1e-6) {
    out.problem = "points are (nearly) collinear: rotation about their line is undetermined";
  } else {
    out.well_conditioned = true;
  }
  return out;
}

void OnsetOptions::validate() const {
  if (!(speed_threshold_mps >= 0))
    throw std::invalid_argument("onset.speed_threshold_mps must be >= 0");
  if (!(sustain_s >= 0)) throw std::invalid_argument("onset.sustain_s must be >= 0");
}

MotionOnset detect_motion_onset(std::span<const int64_t> t_ns, std::span<const double> speed_mps,
                                const OnsetOptions& options) {
  if (t_ns.size() != speed_mps.size()) {
    throw std::invalid_argument("detect_motion_onset: t and speed sizes differ");
  }
  options.validate();
  const auto sustain_ns = static_cast<int64_t>(std::llround(options.sustain_s * 1e9));
  bool in_run = false;
  int64_t run_start = 0;
  for (size_t k = 0; k < t_ns.size(); ++k) {
    if (speed_mps[k] > options.speed_threshold_mps) {  // false for NaN
      if (!in_run) {
        in_run = true;
        run_start = t_ns[k];
      }
      if (t_ns[k] - run_start >= sustain_ns) return {true, run_start};
    } else {
      in_run = false;
    }
  }
  return {};
}

AlignMode parse_align_mode(const std::string& text) {
  if (text == "onset") return AlignMode::kOnsetWindow;
  if (text == "whole") return AlignMode::kWhole;
  if (text == "none") return AlignMode::kNone;
  throw std::invalid_argument("alignment mode must be onset, whole or none (got '" + text + "')");
}

const char* to_string(AlignMode mode) {
  switch (mode) {
    case AlignMode::kOnsetWindow:
      return "onset";
    case AlignMode::kWhole:
      return "whole";
    case AlignMode::kNone:
      return "none";
  }
  return "?";
}

}  // namespace frlio::eval
