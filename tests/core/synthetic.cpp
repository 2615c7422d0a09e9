// Analytic fixtures for the estimator tests.
#include "synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/so3.hpp"

namespace frlio::core::test {
namespace {

constexpr double kG = 9.80665;

// Slab test: entry/exit parameters of a ray against an axis-aligned box.
bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi, double& t_in, double& t_out) {
  t_in = -1e300;
  t_out = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t_in = std::max(t_in, a);
    t_out = std::min(t_out, b);
  }
  return t_in <= t_out;
}

double smootherstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (s * (6 * s - 15) + 10);
}

}  // namespace

double cast_room(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = 1e300;
  double t_in, t_out;
  if (slab(o, d, {-3, -4, 0}, {3, 4, 3.5}, t_in, t_out) && t_out > 0) best = t_out;
  // Solid obstacles: entry distance.
  const Eigen::Vector3d los[2] = {{1.2, 1.5, 0}, {-2.2, -3.0, 0}};
  const Eigen::Vector3d his[2] = {{1.8, 2.3, 3.5}, {-1.0, -2.0, 1.2}};
  for (int b = 0; b < 2; ++b) {
    if (slab(o, d, los[b], his[b], t_in, t_out) && t_in > 0 && t_in < best) best = t_in;
  }
  // A slanted panel (plane x + z = 3.8 restricted to y ∈ [−1, 1], x ∈ [1.5, 3]): breaks symmetry.
  const Eigen::Vector3d n = Eigen::Vector3d(1, 0, 1).normalized();
  const double denom = n.dot(d);
  if (std::abs(denom) > 1e-9) {
    const double t = (3.8 / std::sqrt(2.0) - n.dot(o)) / denom;
    const Eigen::Vector3d p = o + t * d;
    if (t > 0 && t < best && p.y() > -1 && p.y() < 1 && p.x() > 1.5 && p.x() < 3) best = t;
  }
  return best < 1e299 ? best : -1.0;
}

TrajectoryFn wobble_trajectory(double static_s, double amp) {
  return [static_s, amp](double t) {
    const double w = smootherstep((t - static_s) / 1.0);
    const double tm = std::max(0.0, t - static_s);
    Pose pose;
    pose.p_w_i = Eigen::Vector3d(0.2, -0.3, 1.2) +
                 w * amp *
                     Eigen::Vector3d(0.8 * std::sin(0.9 * tm),
                                     0.6 * std::sin(1.3 * tm + 0.5) - 0.6 * std::sin(0.5),
                                     0.25 * std::sin(1.7 * tm));
    const double roll = 0.05 + w * amp * 0.15 * std::sin(2.1 * tm);
    const double pitch =
        -0.04 + w * amp * 0.12 * std::sin(1.6 * tm + 0.3) - w * amp * 0.12 * std::sin(0.3);
    const double yaw = w * amp * 0.8 * std::sin(0.7 * tm);
    pose.R_w_i = so3::exp(Eigen::Vector3d(0, 0, yaw)) * so3::exp(Eigen::Vector3d(0, pitch, 0)) *
                 so3::exp(Eigen::Vector3d(roll, 0, 0));
    return pose;
  };
}

std::vector<ImuSample> make_imu(const TrajectoryFn& traj, double duration_s,
                                const SyntheticConfig& cfg) {
  std::vector<ImuSample> out;
  const double dt = 1.0 / cfg.imu_rate_hz;
  const int n = static_cast<int>(std::floor(duration_s / dt)) + 1;
  constexpr double h = 1e-4;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const Pose p0 = traj(t), pm = traj(t - h), pp = traj(t + h);
    const Eigen::Vector3d a_w = (pp.p_w_i - 2.0 * p0.p_w_i + pm.p_w_i) / (h * h);
    ImuSample s;
    s.t_ns = cfg.t0_ns + static_cast<int64_t>(std::llround(t * 1e9));
    s.gyro_rad_s = so3::log(pm.R_w_i.transpose() * pp.R_w_i) / (2 * h);
    const Eigen::Vector3d f_i = p0.R_w_i.transpose() * (a_w - Eigen::Vector3d(0, 0, -kG));
    s.acc_raw = f_i / cfg.acc_unit_scale;
    out.push_back(s);
  }
  return out;
}

LidarScan make_scan(const TrajectoryFn& traj, double t_start_s, const SyntheticConfig& cfg,
                    int scan_index) {
  LidarScan scan;
  std::mt19937_64 rng(cfg.seed * 7919 + static_cast<uint64_t>(scan_index));
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = cfg.points_per_scan;
  scan.start_ns = cfg.t0_ns + static_cast<int64_t>(std::llround(t_start_s * 1e9));
  const int64_t period_ns = static_cast<int64_t>(std::llround(cfg.scan_period_s * 1e9));
  scan.end_ns = scan.start_ns + period_ns;
  const double el_lo = -7.0 * M_PI / 180.0, el_hi = 52.0 * M_PI / 180.0;
  for (int i = 0; i < n; ++i) {
    // Point 0 at the scan start, the last one exactly at scan end.
    const int64_t t_ns = scan.start_ns + (n > 1 ? period_ns * i / (n - 1) : 0);
    const double t = 1e-9 * double(t_ns - cfg.t0_ns);
    const Pose pose = traj(t);
    const Eigen::Matrix3d R_w_l = pose.R_w_i * cfg.R_i_l;
    const Eigen::Vector3d t_w_l = pose.R_w_i * cfg.t_i_l + pose.p_w_i;
    const double k = double(i + scan_index * n);
    // R2 low-discrepancy sequence (plastic number): fills the field of view in 2-D.
    const double az = 2.0 * M_PI * std::fmod(0.5 + k * 0.7548776662466927, 1.0);
    const double frac = std::fmod(0.5 + k * 0.5698402909980532, 1.0);
    const double el = el_lo + (el_hi - el_lo) * frac;
    const Eigen::Vector3d d_l(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
    const Eigen::Vector3d d_w = R_w_l * d_l;
    double range = cast_room(t_w_l, d_w);
    if (range <= 0.3) continue;
    if (cfg.range_noise_m > 0) range += cfg.range_noise_m * noise(rng);
    const Eigen::Vector3d p_l = d_l * range;
    LidarPoint p;
    p.x_m = float(p_l.x());
    p.y_m = float(p_l.y());
    p.z_m = float(p_l.z());
    p.t_ns = t_ns;
    scan.points.push_back(p);
  }
  return scan;
}

}  // namespace frlio::core::test
