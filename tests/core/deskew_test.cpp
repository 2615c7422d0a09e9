// Deskew on a synthetic rotating/translating scan: every point, including offset 0 and points at
// IMU stamps, lands where the true end-of-scan LiDAR frame sees it.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/imu_model.hpp"
#include "core/scan_trajectory.hpp"
#include "core/so3.hpp"
#include "synthetic.hpp"

namespace frlio::core {
namespace {

test::TrajectoryFn spinning() {
  return [](double t) {
    test::Pose p;
    p.R_w_i = so3::exp(Eigen::Vector3d(0, 0, 3.0 * t + 0.4 * t * t)) *
              so3::exp(Eigen::Vector3d(0.1 * std::sin(4 * t), 0, 0));
    p.p_w_i = Eigen::Vector3d(0.5 * t + 0.3 * t * t, -0.2 * t, 1.0 + 0.1 * std::sin(3 * t));
    return p;
  };
}

TEST(Deskew, RotatingScanMatchesTruthAtScanEnd) {
  const auto traj = spinning();
  test::SyntheticConfig cfg;
  cfg.points_per_scan = 2001;  // period/(n−1) = 50 µs: every 100th point sits on an IMU stamp
  const auto imu = test::make_imu(traj, 1.0, cfg);
  const double t_start = 0.5;
  const LidarScan scan = test::make_scan(traj, t_start, cfg, 0);
  ASSERT_GT(scan.points.size(), 1500u);
  ASSERT_EQ(scan.points.front().t_ns, scan.start_ns);  // an offset-0 point
  // Initial state from truth at scan start (velocity by central difference).
  NavState x;
  const test::Pose p0 = traj(t_start);
  x.t_ns = scan.start_ns;
  x.R_w_i = p0.R_w_i;
  x.p_w_i = p0.p_w_i;
  x.v_w = (traj(t_start + 1e-5).p_w_i - traj(t_start - 1e-5).p_w_i) / 2e-5;
  x.R_i_l = cfg.R_i_l;
  x.t_i_l = cfg.t_i_l;
  const AccelNormaliser n;
  ScanTrajectory tr;
  for (std::size_t k = 1; k < imu.size(); ++k) {
    if (imu[k].t_ns <= x.t_ns) continue;
    if (imu[k - 1].t_ns >= scan.end_ns) break;
    const ImuInput u = midpoint_input(imu[k - 1], imu[k], n);
    const int64_t t1 = std::min(imu[k].t_ns, scan.end_ns);
    tr.push(x, u);
    x = integrate(x, u, 1e-9 * double(t1 - x.t_ns));
    x.t_ns = t1;
  }
  ASSERT_EQ(x.t_ns, scan.end_ns);
  std::vector<Eigen::Vector3f> out;
  EXPECT_EQ(deskew_to_end(scan.points, tr, x, out), 0u);
  ASSERT_EQ(out.size(), scan.points.size());
  // Truth: world point of each return, seen from the true LiDAR pose at scan end.
  const test::Pose pe = traj(1e-9 * double(scan.end_ns - cfg.t0_ns));
  const Eigen::Matrix3d R_w_le = pe.R_w_i * cfg.R_i_l;
  const Eigen::Vector3d t_w_le = pe.R_w_i * cfg.t_i_l + pe.p_w_i;
  double max_err = 0, max_raw = 0, err_first = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const LidarPoint& pt = scan.points[i];
    const test::Pose pp = traj(1e-9 * double(pt.t_ns - cfg.t0_ns));
    const Eigen::Vector3d p_l(pt.x_m, pt.y_m, pt.z_m);
    const Eigen::Vector3d p_w = pp.R_w_i * (cfg.R_i_l * p_l + cfg.t_i_l) + pp.p_w_i;
    const Eigen::Vector3d truth = R_w_le.transpose() * (p_w - t_w_le);
    const double err = (out[i].cast<double>() - truth).norm();
    max_err = std::max(max_err, err);
    max_raw = std::max(max_raw, (p_l - truth).norm());
    if (i == 0) err_first = err;
  }
  EXPECT_GT(max_raw, 0.5);     // without deskew: decimetres at 3 rad/s
  EXPECT_LT(max_err, 1e-3);    // deskewed: float rounding + midpoint integration
  EXPECT_LT(err_first, 1e-3);  // the offset-0 point is compensated (FAST_LIO #371)
}

TEST(Deskew, PoseAtEqualsPropagatedStateAtStamps) {
  NavState x;
  x.v_w = {1, 0, 0};
  x.t_ns = 0;
  ImuInput u;
  u.gyro_rad_s = {0, 0, 1};
  u.acc_m_s2 = {0.5, 0, 9.80665};
  ScanTrajectory tr;
  std::vector<NavState> states{x};
  for (int k = 0; k < 4; ++k) {
    tr.push(x, u);
    x = integrate(x, u, 0.005);
    states.push_back(x);
  }
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  for (int k = 0; k < 5; ++k) {
    const std::size_t s = tr.segment_index(states[k].t_ns);
    tr.pose_at(states[k].t_ns, s, R, p);
    EXPECT_LT((R - states[k].R_w_i).norm(), 1e-14) << k;
    EXPECT_LT((p - states[k].p_w_i).norm(), 1e-14) << k;
  }
}

}  // namespace
}  // namespace frlio::core
