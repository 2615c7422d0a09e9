// Ground-truth interpolation and timestamp association (see association.hpp).
#include "eval/association.hpp"

#include <algorithm>
#include <stdexcept>

namespace frlio::eval {
namespace {

// Index k with t[k] <= q <= t[k+1] (k+1 may equal k at the last sample), or nullopt if outside.
template <typename TimeOf>
std::optional<size_t> bracket(size_t n, TimeOf time_of, int64_t q) {
  if (n == 0 || q < time_of(0) || q > time_of(n - 1)) return std::nullopt;
  size_t lo = 0, hi = n - 1;  // invariant: time_of(lo) <= q <= time_of(hi)
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (time_of(mid) <= q)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace

void AssociationOptions::validate() const {
  if (max_gap_ns <= 0) throw std::invalid_argument("association.max_gap_ns must be > 0");
  if (T_est_gt && !T_est_gt->matrix().allFinite()) {
    throw std::invalid_argument("association.T_est_gt must be finite");
  }
}

std::optional<PoseSample> interpolate_pose(std::span<const PoseSample> gt, int64_t t_ns,
                                           int64_t max_gap_ns, bool* outside) {
  if (outside != nullptr) *outside = false;
  const auto k = bracket(
      gt.size(), [&](size_t i) { return gt[i].t_ns; }, t_ns);
  if (!k) {
    if (outside != nullptr) *outside = true;
    return std::nullopt;
  }
  const PoseSample& a = gt[*k];
  if (a.t_ns == t_ns || *k + 1 >= gt.size()) return PoseSample{t_ns, a.p_w_b, a.q_w_b};
  const PoseSample& b = gt[*k + 1];
  if (b.t_ns == t_ns) return PoseSample{t_ns, b.p_w_b, b.q_w_b};
  if (b.t_ns - a.t_ns > max_gap_ns) return std::nullopt;
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  PoseSample out;
  out.t_ns = t_ns;
  out.p_w_b = (1.0 - s) * a.p_w_b + s * b.p_w_b;
  out.q_w_b = a.q_w_b.slerp(s, b.q_w_b).normalized();  // Eigen's slerp takes the shorter arc
  return out;
}

std::optional<Eigen::Vector3d> interpolate_vector(std::span<const int64_t> t_ns,
                                                  std::span<const Eigen::Vector3d> values,
                                                  int64_t query_ns, int64_t max_gap_ns) {
  const auto k = bracket(
      t_ns.size(), [&](size_t i) { return t_ns[i]; }, query_ns);
  if (!k) return std::nullopt;
  if (t_ns[*k] == query_ns || *k + 1 >= t_ns.size()) return values[*k];
  if (t_ns[*k + 1] == query_ns) return values[*k + 1];
  if (t_ns[*k + 1] - t_ns[*k] > max_gap_ns) return std::nullopt;
  const double s =
      static_cast<double>(query_ns - t_ns[*k]) / static_cast<double>(t_ns[*k + 1] - t_ns[*k]);
  return ((1.0 - s) * values[*k] + s * values[*k + 1]).eval();
}

Association associate(std::span<const PoseSample> est, std::span<const PoseSample> gt,
                      const AssociationOptions& options) {
  options.validate();
  Association out;
  out.est_index.reserve(est.size());
  out.est.reserve(est.size());
  out.gt.reserve(est.size());
  for (size_t i = 0; i < est.size(); ++i) {
    const int64_t t = est[i].t_ns + options.time_offset_ns;
    bool outside = false;
    const auto ref = interpolate_pose(gt, t, options.max_gap_ns, &outside);
    if (!ref) {
      (outside ? out.dropped_outside : out.dropped_gap) += 1;
      continue;
    }
    PoseSample e{t, est[i].p_w_b, est[i].q_w_b};
    if (options.T_est_gt) e = apply_extrinsic(e, *options.T_est_gt);
    out.est_index.push_back(i);
    out.est.push_back(e);
    out.gt.push_back(*ref);
  }
  return out;
}

PoseSample apply_extrinsic(const PoseSample& pose_w_e, const Eigen::Isometry3d& T_e_b) {
  return {pose_w_e.t_ns, pose_w_e.p_w_b + pose_w_e.q_w_b * T_e_b.translation(),
          (pose_w_e.q_w_b * Eigen::Quaterniond(T_e_b.rotation())).normalized()};
}

std::vector<PoseSample> transform_poses(std::span<const PoseSample> poses,
                                        const Eigen::Matrix3d& R_a_b,
                                        const Eigen::Vector3d& t_a_b) {
  const Eigen::Quaterniond q_a_b(R_a_b);
  std::vector<PoseSample> out;
  out.reserve(poses.size());
  for (const PoseSample& pose : poses) {
    out.push_back({pose.t_ns, R_a_b * pose.p_w_b + t_a_b, (q_a_b * pose.q_w_b).normalized()});
  }
  return out;
}

}  // namespace frlio::eval
