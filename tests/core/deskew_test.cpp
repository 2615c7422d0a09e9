// Deskew on a synthetic rotating/translating scan: every point, including offset 0 and points at
// IMU stamps, lands where the true end-of-scan LiDAR frame sees it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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

// Reference: the deskew formula evaluated literally per point with pose_at (matrix Exp).
Eigen::Vector3d deskew_reference(const LidarPoint& pt, const ScanTrajectory& tr,
                                 const NavState& e) {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  tr.pose_at(pt.t_ns, tr.segment_index(pt.t_ns), R, p);
  const Eigen::Vector3d p_l(pt.x_m, pt.y_m, pt.z_m);
  const Eigen::Vector3d p_w = R * (e.R_i_l * p_l + e.t_i_l) + p;
  return e.R_i_l.transpose() * (e.R_w_i.transpose() * (p_w - e.p_w_i) - e.t_i_l);
}

// The per-segment factorised deskew equals the literal formula to float rounding, for any
// extrinsic, unsorted and repeated times, points outside the trajectory (rotation > 0.05 rad:
// the closed-form branch) and non-finite points.
TEST(Deskew, FactorisedFormEqualsLiteralFormula) {
  NavState x;
  x.t_ns = 1'000'000'000;
  x.R_w_i = so3::exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  x.p_w_i = {4.0, -1.0, 2.0};
  x.v_w = {1.5, -0.5, 0.2};
  ScanTrajectory tr;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {  // 20 × 5 ms with changing rates up to 4 rad/s
    ImuInput in;
    in.gyro_rad_s = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 4.0;
    in.acc_m_s2 = Eigen::Vector3d(u(rng), u(rng), 9.8 + u(rng));
    tr.push(x, in);
    x = integrate(x, in, 0.005);
    x.t_ns += 5'000'000;
  }
  std::vector<LidarPoint> pts;
  for (int i = 0; i < 3000; ++i) {
    LidarPoint p;
    p.x_m = static_cast<float>(30.0 * u(rng));
    p.y_m = static_cast<float>(30.0 * u(rng));
    p.z_m = static_cast<float>(5.0 * u(rng));
    // 40 ms before the first segment to 40 ms after scan end; every 7th point repeats a time.
    const int64_t span_ns = 180'000'000;
    p.t_ns = 1'000'000'000 - 40'000'000 + int64_t(double(span_ns) * 0.5 * (u(rng) + 1.0));
    if (i % 7 == 6) p.t_ns = pts.back().t_ns;
    pts.push_back(p);
  }
  std::sort(pts.begin(), pts.begin() + 2000,
            [](const LidarPoint& a, const LidarPoint& b) { return a.t_ns < b.t_ns; });
  pts[10].x_m = std::numeric_limits<float>::quiet_NaN();
  pts[2500].z_m = std::numeric_limits<float>::infinity();
  for (const bool identity : {true, false}) {
    x.R_i_l = identity ? Eigen::Matrix3d::Identity() : so3::exp(Eigen::Vector3d(0.02, -0.7, 0.1));
    x.t_i_l = {-0.011, -0.02329, 0.04412};
    std::vector<Eigen::Vector3f> out;
    ASSERT_EQ(deskew_to_end(pts, tr, x, out), 2u);
    ASSERT_EQ(out.size(), pts.size() - 2);
    std::size_t j = 0;
    double max_rel = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i == 10 || i == 2500) continue;
      const Eigen::Vector3d ref = deskew_reference(pts[i], tr, x);
      max_rel = std::max(max_rel, (out[j++].cast<double>() - ref).norm() / (1.0 + ref.norm()));
    }
    EXPECT_LT(max_rel, 1.5e-7) << "identity extrinsic " << identity;  // float rounding
  }
  std::vector<Eigen::Vector3f> out(5);
  EXPECT_EQ(deskew_to_end(pts, ScanTrajectory{}, x, out), pts.size());  // no trajectory
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace frlio::core
