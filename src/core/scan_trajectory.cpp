// Scan trajectory and backward deskew; docs/estimator.md §Deskew.
#include "core/scan_trajectory.hpp"

#include <cmath>

#include "core/so3.hpp"

namespace frlio::core {

void ScanTrajectory::push(const NavState& x, const ImuInput& u) {
  TrajectorySegment s;
  s.t0_ns = x.t_ns;
  s.R_w_i = x.R_w_i;
  s.p_w_i = x.p_w_i;
  s.v_w = x.v_w;
  s.omega_i = u.gyro_rad_s - x.b_g;
  s.a_w = x.R_w_i * (u.acc_m_s2 - x.b_a) + x.g_w;
  segments_.push_back(s);
}

std::size_t ScanTrajectory::segment_index(int64_t t_ns, std::size_t hint) const {
  std::size_t k = hint < segments_.size() ? hint : 0;
  if (k > 0 && segments_[k].t0_ns > t_ns) k = 0;  // hint ahead of t: restart
  while (k + 1 < segments_.size() && segments_[k + 1].t0_ns <= t_ns) ++k;
  return k;
}

void ScanTrajectory::pose_at(int64_t t_ns, std::size_t k, Eigen::Matrix3d& R_w_i,
                             Eigen::Vector3d& p_w_i) const {
  const TrajectorySegment& s = segments_[k];
  const double dt = 1e-9 * double(t_ns - s.t0_ns);
  R_w_i = s.R_w_i * so3::exp(s.omega_i * dt);
  p_w_i = s.p_w_i + s.v_w * dt + 0.5 * s.a_w * (dt * dt);
}

std::size_t deskew_to_end(std::span<const LidarPoint> points, const ScanTrajectory& trajectory,
                          const NavState& e, std::vector<Eigen::Vector3f>& out) {
  out.clear();
  out.reserve(points.size());
  if (trajectory.empty()) return points.size();
  std::size_t skipped = 0;
  std::size_t seg = 0;
  // Consecutive points often share a stamp (or nearly): cache the last pose.
  int64_t cached_t = 0;
  bool have_cache = false;
  Eigen::Matrix3d R_tau;
  Eigen::Vector3d p_tau;
  Eigen::Matrix3d A;  // R_i_lᵀ R_eᵀ R_τ R_i_l
  Eigen::Vector3d b;  // R_i_lᵀ (R_eᵀ (R_τ t_i_l + p_τ − p_e) − t_i_l)
  const Eigen::Matrix3d Re_t = e.R_w_i.transpose();
  const Eigen::Matrix3d Ril_t = e.R_i_l.transpose();
  for (const LidarPoint& pt : points) {
    if (!std::isfinite(pt.x_m) || !std::isfinite(pt.y_m) || !std::isfinite(pt.z_m)) {
      ++skipped;
      continue;
    }
    if (!have_cache || pt.t_ns != cached_t) {
      seg = trajectory.segment_index(pt.t_ns, seg);
      trajectory.pose_at(pt.t_ns, seg, R_tau, p_tau);
      const Eigen::Matrix3d Re_Rtau = Re_t * R_tau;
      A = Ril_t * Re_Rtau * e.R_i_l;
      b = Ril_t * (Re_Rtau * e.t_i_l + Re_t * (p_tau - e.p_w_i) - e.t_i_l);
      cached_t = pt.t_ns;
      have_cache = true;
    }
    const Eigen::Vector3d p_l(pt.x_m, pt.y_m, pt.z_m);
    out.push_back((A * p_l + b).cast<float>());
  }
  return skipped;
}

}  // namespace frlio::core
