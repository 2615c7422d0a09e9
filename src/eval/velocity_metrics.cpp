// Velocity metrics (see velocity_metrics.hpp).
#include "eval/velocity_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "eval/association.hpp"
#include "eval/statistics.hpp"

namespace frlio::eval {

std::vector<VelocitySample> mocap_body_velocity(std::span<const PoseSample> gt,
                                                const SavitzkyGolayOptions& options) {
  std::vector<int64_t> t(gt.size());
  std::vector<Eigen::Vector3d> p(gt.size());
  for (size_t k = 0; k < gt.size(); ++k) {
    t[k] = gt[k].t_ns;
    p[k] = gt[k].p_w_b;
  }
  const std::vector<Eigen::Vector3d> v_w = savgol_derivative(t, p, options);
  std::vector<VelocitySample> out(gt.size());
  for (size_t k = 0; k < gt.size(); ++k) {
    out[k] = {t[k], gt[k].q_w_b.conjugate() * v_w[k]};
  }
  return out;
}

Eigen::Vector3d peak_to_peak(std::span<const Eigen::Vector3d> values) {
  Eigen::Vector3d result = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& v : values) {
      if (std::isnan(v(axis))) continue;
      lo = std::min(lo, v(axis));
      hi = std::max(hi, v(axis));
    }
    result(axis) = hi >= lo ? hi - lo : 0.0;
  }
  return result;
}

VelocityResult compare_velocity(std::span<const VelocitySample> est,
                                std::span<const VelocitySample> reference, int64_t time_offset_ns,
                                int64_t max_gap_ns, std::string reference_name) {
  VelocityResult out;
  out.reference = std::move(reference_name);
  std::vector<int64_t> ref_t;
  std::vector<Eigen::Vector3d> ref_v;
  ref_t.reserve(reference.size());
  ref_v.reserve(reference.size());
  for (const auto& s : reference) {
    if (!s.v_b.allFinite()) continue;  // SG edges/gaps
    if (!ref_t.empty() && s.t_ns <= ref_t.back()) continue;
    ref_t.push_back(s.t_ns);
    ref_v.push_back(s.v_b);
  }
  for (const auto& s : est) {
    if (!s.v_b.allFinite()) continue;
    const int64_t t = s.t_ns + time_offset_ns;
    const auto ref = interpolate_vector(ref_t, ref_v, t, max_gap_ns);
    if (!ref) continue;
    out.t_ns.push_back(t);
    out.v_est.push_back(s.v_b);
    out.v_ref.push_back(*ref);
  }
  out.count = out.t_ns.size();
  if (out.count == 0) return out;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < out.count; ++k) {
    const Eigen::Vector3d e = out.v_est[k] - out.v_ref[k];
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  const double n = static_cast<double>(out.count);
  out.mean_error_mps = sum / n;
  out.rmse_mps = (sum_sq / n).cwiseSqrt();
  out.est_peak_to_peak_mps = peak_to_peak(out.v_est);
  out.ref_peak_to_peak_mps = peak_to_peak(out.v_ref);
  return out;
}

FilterNoiseResult filter_noise(std::span<const VelocitySample> filtered,
                               std::span<const VelocitySample> raw) {
  FilterNoiseResult out;
  std::vector<double> diff[3];
  std::vector<Eigen::Vector3d> raw_used, filtered_used;
  size_t j = 0;
  for (const auto& f : filtered) {
    while (j < raw.size() && raw[j].t_ns < f.t_ns) ++j;
    if (j >= raw.size()) break;
    if (raw[j].t_ns != f.t_ns || !raw[j].v_b.allFinite() || !f.v_b.allFinite()) continue;
    for (int axis = 0; axis < 3; ++axis) diff[axis].push_back(raw[j].v_b(axis) - f.v_b(axis));
    raw_used.push_back(raw[j].v_b);
    filtered_used.push_back(f.v_b);
  }
  out.count = raw_used.size();
  for (int axis = 0; axis < 3; ++axis) out.removed_std_mps(axis) = population_std(diff[axis]);
  out.raw_peak_to_peak_mps = peak_to_peak(raw_used);
  out.filtered_peak_to_peak_mps = peak_to_peak(filtered_used);
  return out;
}

}  // namespace frlio::eval
