// ATE and RPE (see trajectory_metrics.hpp).
#include "eval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "eval/statistics.hpp"

namespace frlio::eval {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// T_w_i⁻¹ T_w_j as (R, t): R = R_iᵀ R_j, t = R_iᵀ (p_j − p_i).
struct Relative {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
};

Relative relative(const PoseSample& i, const PoseSample& j) {
  const Eigen::Quaterniond qi_inv = i.q_w_b.conjugate();
  return {qi_inv * j.q_w_b, qi_inv * (j.p_w_b - i.p_w_b)};
}

}  // namespace

double rotation_angle_deg(const Eigen::Quaterniond& q) {
  // angle = 2 atan2(|v|, |w|): robust near 0 and π, independent of the sign of q.
  return 2.0 * std::atan2(q.vec().norm(), std::fabs(q.w())) * kRadToDeg;
}

AteResult compute_ate(std::span<const PoseSample> est, std::span<const PoseSample> gt) {
  if (est.size() != gt.size()) throw std::invalid_argument("compute_ate: est and gt sizes differ");
  AteResult out;
  out.t_ns.reserve(est.size());
  out.translation_error_m.reserve(est.size());
  out.rotation_error_deg.reserve(est.size());
  for (size_t k = 0; k < est.size(); ++k) {
    out.t_ns.push_back(est[k].t_ns);
    out.translation_error_m.push_back((est[k].p_w_b - gt[k].p_w_b).norm());
    out.rotation_error_deg.push_back(rotation_angle_deg(gt[k].q_w_b.conjugate() * est[k].q_w_b));
  }
  out.translation_m = compute_stats(out.translation_error_m);
  out.rotation_deg = compute_stats(out.rotation_error_deg);
  return out;
}

ErrorStats compute_tilt_deg(std::span<const PoseSample> est, std::span<const PoseSample> gt) {
  if (est.size() != gt.size()) {
    throw std::invalid_argument("compute_tilt_deg: est and gt sizes differ");
  }
  std::vector<double> tilt(est.size());
  for (size_t k = 0; k < est.size(); ++k) {
    const Eigen::Vector3d up_est = est[k].q_w_b.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_gt = gt[k].q_w_b.conjugate() * Eigen::Vector3d::UnitZ();
    // atan2 of |a×b| and a·b: accurate at small angles, where acos is not.
    tilt[k] = std::atan2(up_est.cross(up_gt).norm(), up_est.dot(up_gt)) * 180.0 / M_PI;
  }
  return compute_stats(tilt);
}

void RpeOptions::validate() const {
  if (!(delta_s > 0)) throw std::invalid_argument("rpe.delta_s must be > 0");
}

RpeResult compute_rpe(std::span<const PoseSample> est, std::span<const PoseSample> gt,
                      const RpeOptions& options) {
  options.validate();
  if (est.size() != gt.size()) throw std::invalid_argument("compute_rpe: est and gt sizes differ");
  RpeResult out;
  out.delta_s = options.delta_s;
  const auto delta_ns = static_cast<int64_t>(std::llround(options.delta_s * 1e9));
  const size_t n = est.size();
  int64_t tol_ns = static_cast<int64_t>(std::llround(options.tolerance_s * 1e9));
  if (options.tolerance_s < 0) {
    std::vector<int64_t> dt;
    dt.reserve(n);
    for (size_t k = 1; k < n; ++k) dt.push_back(est[k].t_ns - est[k - 1].t_ns);
    if (!dt.empty()) {
      std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
      tol_ns = dt[dt.size() / 2] / 2 + 1000;  // + 1 µs for stamp rounding
    } else {
      tol_ns = 0;
    }
  }
  size_t j = 0;
  for (size_t i = 0; i < n;) {
    const int64_t target = est[i].t_ns + delta_ns;
    j = std::max(j, i + 1);
    while (j + 1 < n && std::llabs(est[j + 1].t_ns - target) <= std::llabs(est[j].t_ns - target))
      ++j;
    if (j >= n) break;
    const bool accepted = std::llabs(est[j].t_ns - target) <= tol_ns;
    if (accepted) {
      const Relative dq = relative(gt[i], gt[j]);
      const Relative dp = relative(est[i], est[j]);
      // E = dQ⁻¹ dP: rot = dq_rᵀ dp_r, trans = dq_rᵀ (dp_t − dq_t).
      const Eigen::Quaterniond dq_inv = dq.q.conjugate();
      out.t_ns.push_back(est[i].t_ns);
      out.translation_error_m.push_back((dq_inv * (dp.t - dq.t)).norm());
      out.rotation_error_deg.push_back(rotation_angle_deg(dq_inv * dp.q));
    }
    if (options.all_pairs) {
      ++i;
    } else if (accepted) {
      i = j;
    } else {
      // No partner for i within tolerance (a gap): restart at the first pose past the target.
      size_t next = i + 1;
      while (next < n && est[next].t_ns < target) ++next;
      i = std::max(next, i + 1);
    }
  }
  out.translation_m = compute_stats(out.translation_error_m);
  out.rotation_deg = compute_stats(out.rotation_error_deg);
  return out;
}

}  // namespace frlio::eval
