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
  if (trajectory.empty()) return points.size();
  out.resize(points.size());  // Vector3f's default constructor leaves it uninitialised: cheap
  // With q = R_i_l p_l + t_i_l, R_τ = R_s Exp(ω dt), p_τ = p_s + v dt + ½ a dt² and
  // G = R_i_lᵀ R_eᵀ the point formula becomes p_l' = M Exp(ω dt) q + c + dt (u + dt w) with
  // per-segment M = G R_s, c = G (p_s − p_e) − R_i_lᵀ t_i_l, u = G v, w = ½ G a: each point costs
  // one vector Rodrigues rotation and one 3×3 product, no trigonometry for ω dt < 0.05 rad.
  const Eigen::Matrix3d Ril_t = e.R_i_l.transpose();
  const Eigen::Matrix3d G = Ril_t * e.R_w_i.transpose();
  const Eigen::Vector3d c_end = Ril_t * e.t_i_l;
  const bool identity_extrinsic = e.R_i_l == Eigen::Matrix3d::Identity();
  const std::span<const TrajectorySegment> segs = trajectory.segments();
  std::size_t seg = 0;
  bool have_seg = false;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), u = c, w = c, omega = c;
  int64_t t0_ns = 0;
  std::size_t n = 0;
  for (const LidarPoint& pt : points) {
    if (!std::isfinite(pt.x_m) || !std::isfinite(pt.y_m) || !std::isfinite(pt.z_m)) continue;
    // segment_index(t, seg), inlined: points are time sorted, so this rarely moves.
    std::size_t k = seg;
    if (k > 0 && segs[k].t0_ns > pt.t_ns) k = 0;
    while (k + 1 < segs.size() && segs[k + 1].t0_ns <= pt.t_ns) ++k;
    if (!have_seg || k != seg) {
      const TrajectorySegment& s = segs[k];
      M = G * s.R_w_i;
      c = G * (s.p_w_i - e.p_w_i) - c_end;
      u = G * s.v_w;
      w = 0.5 * (G * s.a_w);
      omega = s.omega_i;
      t0_ns = s.t0_ns;
      seg = k;
      have_seg = true;
    }
    const double dt = 1e-9 * double(pt.t_ns - t0_ns);
    const Eigen::Vector3d p_l(pt.x_m, pt.y_m, pt.z_m);
    const Eigen::Vector3d q = identity_extrinsic ? Eigen::Vector3d(p_l + e.t_i_l)
                                                 : Eigen::Vector3d(e.R_i_l * p_l + e.t_i_l);
    const Eigen::Vector3d r = so3::exp_apply(omega * dt, q);
    out[n++] = (M * r + c + dt * (u + dt * w)).cast<float>();
  }
  out.resize(n);
  return points.size() - n;
}

}  // namespace frlio::core
