// Static IMU initialisation; see imu_init.hpp and docs/estimator.md §Initialisation.
#include "core/imu_init.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace frlio::core {

Eigen::Matrix3d level_attitude(const Eigen::Vector3d& f_i) {
  const double roll = std::atan2(f_i.y(), f_i.z());
  const double pitch = std::atan2(-f_i.x(), std::hypot(f_i.y(), f_i.z()));
  return (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

StateMatrix initial_covariance(const InitialCovarianceParams& c) {
  StateVector d;
  d << Eigen::Vector3d::Constant(c.pos_var), Eigen::Vector3d::Constant(c.rot_var),
      Eigen::Vector3d::Constant(c.R_i_l_var), Eigen::Vector3d::Constant(c.t_i_l_var),
      Eigen::Vector3d::Constant(c.vel_var), Eigen::Vector3d::Constant(c.b_g_var),
      Eigen::Vector3d::Constant(c.b_a_var), Eigen::Vector2d::Constant(c.grav_var);
  return d.asDiagonal();
}

InitResult static_init(std::span<const ImuSample> samples, const InitParams& params,
                       const ExtrinsicParams& extrinsic) {
  InitResult r;
  InitStatistics& st = r.stats;
  st.samples = static_cast<int>(samples.size());
  if (samples.size() < 2) return r;
  st.span_s = 1e-9 * double(samples.back().t_ns - samples.front().t_ns);
  if (st.samples < params.min_samples || st.span_s < params.duration_s) return r;

  for (const ImuSample& s : samples) {
    st.mean_gyro_rad_s += s.gyro_rad_s;
    st.mean_acc_raw += s.acc_raw;
  }
  const double n = double(samples.size());
  st.mean_gyro_rad_s /= n;
  st.mean_acc_raw /= n;
  // Spread of block means: a drone on its skids or in hover vibrates at rotor frequencies (and
  // their aliases), which a sample-wise spread would call motion; block means keep only the
  // slow changes that real motion makes.
  const int64_t block_ns = static_cast<int64_t>(std::max(params.motion_block_s, 0.0) * 1e9);
  double gyro_var = 0.0;
  double acc_var = 0.0;
  std::size_t begin = 0;
  while (begin < samples.size()) {
    std::size_t end = begin + 1;
    while (end < samples.size() && samples[end].t_ns - samples[begin].t_ns < block_ns) ++end;
    Eigen::Vector3d g = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    for (std::size_t k = begin; k < end; ++k) {
      g += samples[k].gyro_rad_s;
      a += samples[k].acc_raw;
    }
    const double m = double(end - begin);
    gyro_var += (g / m - st.mean_gyro_rad_s).squaredNorm();
    acc_var += (a / m - st.mean_acc_raw).squaredNorm();
    ++st.blocks;
    begin = end;
  }
  const double acc_norm = st.mean_acc_raw.norm();
  st.gyro_std_rad_s = std::sqrt(gyro_var / st.blocks);
  st.acc_std_ratio = acc_norm > 0.0 ? std::sqrt(acc_var / st.blocks) / acc_norm : INFINITY;

  // Unit plausibility: a static IMU reads 1 g; accept ±50 % (scale errors are far smaller).
  r.normaliser = AccelNormaliser::from_static_mean(acc_norm, params.acc_unit, params.gravity_m_s2,
                                                   params.rescale_acc_to_gravity);
  const double unit_factor =
      r.normaliser.unit() == AccelerationUnit::kG ? params.gravity_m_s2 : 1.0;
  const double norm_m_s2 = acc_norm * unit_factor;
  if (!std::isfinite(norm_m_s2) || norm_m_s2 < 0.5 * params.gravity_m_s2 ||
      norm_m_s2 > 1.5 * params.gravity_m_s2) {
    r.outcome = InitOutcome::kBadAccel;
    return r;
  }
  if (st.gyro_std_rad_s > params.max_gyro_std_rad_s ||
      st.acc_std_ratio > params.max_acc_std_ratio ||
      st.mean_gyro_rad_s.norm() > params.max_gyro_bias_rad_s) {
    r.outcome = InitOutcome::kMoving;
    return r;
  }

  NavState& x = r.state;
  x.t_ns = samples.back().t_ns;
  const Eigen::Vector3d f_i = st.mean_acc_raw / acc_norm;  // unit specific force, body
  if (params.gravity_align) {
    x.R_w_i = level_attitude(f_i);
    x.g_w = Eigen::Vector3d(0.0, 0.0, -params.gravity_m_s2);
  } else {
    x.R_w_i.setIdentity();
    x.g_w = -params.gravity_m_s2 * f_i;
  }
  x.b_g = st.mean_gyro_rad_s;
  x.b_a.setZero();
  x.R_i_l = extrinsic.R_i_l;
  x.t_i_l = extrinsic.t_i_l_m;
  r.outcome = InitOutcome::kOk;
  return r;
}

}  // namespace frlio::core
