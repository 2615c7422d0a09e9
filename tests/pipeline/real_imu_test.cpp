// The estimator's IMU path on real IMUs: gyro samples read from real ROS 1 bags (decoded, converted
// and integrated exactly as replay does) reproduce the orientation the sensor's own attitude filter
// reports over short windows. The Xsens MTi (a wheeled robot) and the AR.Drone (a quadrotor in
// flight) publish that orientation in the same sensor_msgs/Imu message; it is an on-board estimate,
// not ground truth, so the bounds are loose against it and strict against not integrating at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/imu_init.hpp"
#include "core/imu_model.hpp"
#include "core/nav_state.hpp"
#include "core/so3.hpp"
#include "core/standstill.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/codec/ros1.hpp"
#include "io/codec/sensor_conversions.hpp"
#include "io/msg/odometry.hpp"
#include "io/rosbag2/ros1_reader.hpp"

namespace frlio {
namespace {

struct RealImu {
  std::vector<core::ImuSample> samples;
  std::vector<Eigen::Quaterniond> orientation;  // the sensor's own estimate, same stamps
};

// Every Imu message on `topic`, in bag order, stamped by header time.
RealImu read_imu(const std::string& path, const std::string& topic) {
  RealImu out;
  auto bag = io::open_bag(path);
  bag->set_topic_filter({topic});
  io::BagMessageView view;
  io::msg::Imu m;
  while (bag->next(view)) {
    if (!io::codec::decode_ros1(view.data, m).ok()) continue;
    out.samples.push_back(io::codec::to_imu_sample(m));
    out.orientation.emplace_back(m.orientation.w, m.orientation.x, m.orientation.y,
                                 m.orientation.z);
    out.orientation.back().normalize();
  }
  return out;
}

// Per window: the rotation the reference reports and the one integrated from the gyro, both
// as rotation vectors in the body frame at the window start (Log(R_0ᵀ R_end)).
struct Windows {
  std::vector<Eigen::Vector3d> reference_rad;
  std::vector<Eigen::Vector3d> integrated_rad;
};

// From the reference orientation at each window start, integrates the gyro over window_s with the
// estimator's own propagation (core::propagate_state: midpoint rule, bias b_g) and records both
// rotations. Windows with a stamp gap over max_dt_s or a non-increasing stamp are skipped.
Windows integrate_windows(const RealImu& imu, double window_s, double max_dt_s,
                          const Eigen::Vector3d& b_g) {
  Windows w;
  const auto window_ns = static_cast<int64_t>(window_s * 1e9);
  const auto max_dt_ns = static_cast<int64_t>(max_dt_s * 1e9);
  const core::AccelNormaliser unit;  // only the attitude is compared
  std::size_t start = 0;
  while (start + 1 < imu.samples.size()) {
    core::NavState x;
    x.t_ns = imu.samples[start].t_ns;
    x.R_w_i = imu.orientation[start].toRotationMatrix();
    x.b_g = b_g;
    const Eigen::Matrix3d R0 = x.R_w_i;
    std::size_t k = start;
    bool gap = false;
    while (k + 1 < imu.samples.size() &&
           imu.samples[k + 1].t_ns - imu.samples[start].t_ns <= window_ns) {
      const int64_t dt_ns = imu.samples[k + 1].t_ns - imu.samples[k].t_ns;
      if (dt_ns <= 0 || dt_ns > max_dt_ns) gap = true;
      x = core::propagate_state(x, imu.samples[k], imu.samples[k + 1], unit);
      ++k;
    }
    if (k == start || k + 1 >= imu.samples.size()) break;  // the last, partial window
    if (!gap) {
      w.reference_rad.push_back(
          core::so3::log(R0.transpose() * imu.orientation[k].toRotationMatrix()));
      w.integrated_rad.push_back(core::so3::log(R0.transpose() * x.R_w_i));
    }
    start = k;
  }
  return w;
}

// The constant gyro bias that best explains the differences (first order: the integrated
// rotation exceeds the reference by b·T).
Eigen::Vector3d fitted_bias(const Windows& w, double window_s) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < w.reference_rad.size(); ++i) {
    sum += w.integrated_rad[i] - w.reference_rad[i];
  }
  return w.reference_rad.empty()
             ? sum
             : Eigen::Vector3d(sum / (window_s * double(w.reference_rad.size())));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Median over windows of |e·axis| (axis = 0, 1, 2) or |e| (axis = -1).
double median_abs(const std::vector<Eigen::Vector3d>& e, int axis) {
  std::vector<double> v;
  for (const Eigen::Vector3d& x : e) v.push_back(axis < 0 ? x.norm() : std::abs(x(axis)));
  return median(v);
}

std::vector<Eigen::Vector3d> differences(const Windows& w) {
  std::vector<Eigen::Vector3d> d;
  for (std::size_t i = 0; i < w.reference_rad.size(); ++i) {
    d.push_back(w.integrated_rad[i] - w.reference_rad[i]);
  }
  return d;
}

// 1 s windows (no gap over 50 ms) integrated with one constant gyro bias fitted over the whole
// recording, as static init or the filter would estimate it.
std::pair<Eigen::Vector3d, Windows> windows_with_fitted_bias(const RealImu& imu) {
  const Eigen::Vector3d b_g =
      fitted_bias(integrate_windows(imu, 1.0, 0.05, Eigen::Vector3d::Zero()), 1.0);
  return {b_g, integrate_windows(imu, 1.0, 0.05, b_g)};
}

std::string real(const std::string& rel) {
  return std::string(FRLIO_SHARED_DATA_DIR) + "/" + rel;
}

#define REQUIRE_REAL_BAG(path)                                                      \
  if (!io::rosbag2::Ros1Reader::available()) GTEST_SKIP() << "built without ROS 1"; \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << (path)

// Skips unless the bag can be read, then reads `topic` into `var`.
#define READ_REAL_IMU(var, rel, topic)      \
  const std::string var##_path = real(rel); \
  REQUIRE_REAL_BAG(var##_path);             \
  const RealImu var = read_imu(var##_path, topic)

TEST(RealImu, XsensGyroIntegrationFollowsTheSensorsOrientation) {
  READ_REAL_IMU(imu, "robot_localization/test1_xsens_stereo_2014.bag", "/xsens/imu_data");
  ASSERT_GT(imu.samples.size(), 10000u);
  // The raw rates carry a turn-on bias (here ~0.05 rad/s in z) that the Xsens filter removes.
  const auto [b_g, w] = windows_with_fitted_bias(imu);
  EXPECT_LT(b_g.norm(), 0.1);  // a MEMS gyro's bias, not a unit or axis mistake
  ASSERT_GT(w.reference_rad.size(), 100u);
  const double rotation = median_abs(w.reference_rad, -1);
  const double error = median_abs(differences(w), -1);
  std::printf(
      "xsens: %zu windows of 1 s, bias (%.4f %.4f %.4f) rad/s: rotation median %.4f rad, "
      "integrated - reference median %.4f rad\n",
      w.reference_rad.size(), b_g.x(), b_g.y(), b_g.z(), rotation, error);
  // A wrong sign, axis order, unit or frame convention leaves errors as large as the rotation.
  EXPECT_LT(error, 0.25 * rotation);
  EXPECT_LT(error, 0.02);
}

TEST(RealImu, ArdroneGyroIntegrationFollowsTheSensorsHeadingInFlight) {
  READ_REAL_IMU(imu, "robot_localization/test3_ardrone_2014-10-02.bag", "/ardrone/imu");
  ASSERT_GT(imu.samples.size(), 20000u);
  const auto [b_g, w] = windows_with_fitted_bias(imu);
  EXPECT_LT(b_g.norm(), 0.1);
  ASSERT_GT(w.reference_rad.size(), 80u);
  const std::vector<Eigen::Vector3d> d = differences(w);
  std::printf(
      "ardrone: %zu windows of 1 s, bias (%.4f %.4f %.4f) rad/s; per axis x/y/z: rotation "
      "median %.4f / %.4f / %.4f rad, integrated - reference %.4f / %.4f / %.4f\n",
      w.reference_rad.size(), b_g.x(), b_g.y(), b_g.z(), median_abs(w.reference_rad, 0),
      median_abs(w.reference_rad, 1), median_abs(w.reference_rad, 2), median_abs(d, 0),
      median_abs(d, 1), median_abs(d, 2));
  // Heading, where the drone's own estimate is gyro-driven. Its roll and pitch lean on the
  // accelerometer (their reported rates fall well short of the gyro's), so they are no reference
  // for gyro integration and are only printed.
  EXPECT_LT(median_abs(d, 2), 0.25 * median_abs(w.reference_rad, 2));
}

// The standstill latch on a real IMU: the Xsens robot stands for about 1.2 s, then drives off.
// Static init accepts its first second; the latch, fed 0.1 s means as the estimator feeds it one
// scan interval at a time, must let go no later than the first wheel-odometry sample that moves
// (0.02 m/s or 0.02 rad/s). That is the direction that matters in flight: holding a moving
// vehicle still. Measured: released by the specific force at the first interval (1.05-1.15 s,
// 0.35 m/s² off init's), 0.07 s before the 10 Hz wheel odometry reports the motion. The other
// direction (no release while truly at rest) is EstimatorSim.StandstillHoldEndsAtTheFirstMotion.
TEST(RealImu, XsensStandstillEndsWhenTheRobotDrivesOff) {
  READ_REAL_IMU(imu, "robot_localization/test1_xsens_stereo_2014.bag", "/xsens/imu_data");
  ASSERT_GT(imu.samples.size(), 10000u);
  const int64_t t0_ns = imu.samples.front().t_ns;
  const auto seconds = [t0_ns](int64_t t_ns) { return 1e-9 * double(t_ns - t0_ns); };

  double wheels_move_s = -1.0;
  auto bag = io::open_bag(imu_path);
  bag->set_topic_filter({"/wheel_odometry"});
  io::BagMessageView view;
  io::msg::Odometry odom;
  while (wheels_move_s < 0.0 && bag->next(view)) {
    if (!io::codec::decode_ros1(view.data, odom).ok()) continue;
    const auto& v = odom.twist.twist;
    if (std::hypot(v.linear.x, v.linear.y) > 0.02 || std::abs(v.angular.z) > 0.02) {
      wheels_move_s = seconds(int64_t(odom.header.stamp.sec) * 1'000'000'000 +
                              int64_t(odom.header.stamp.nanosec));
    }
  }
  ASSERT_GT(wheels_move_s, 1.0);  // the recording starts with the robot at rest

  std::size_t k = 0;
  while (k < imu.samples.size() && seconds(imu.samples[k].t_ns) < 1.05) ++k;  // >= 1 s, 100 samples
  const core::InitParams init;  // the defaults: 1 s window, motion check on 0.1 s means
  const core::InitResult r = core::static_init(
      std::span<const core::ImuSample>(imu.samples.data(), k), init, core::ExtrinsicParams{});
  ASSERT_EQ(r.outcome, core::InitOutcome::kOk);
  core::StandstillParams hold;
  hold.enabled = true;
  core::StandstillLatch latch(hold);
  latch.arm(r.normaliser.to_m_s2(r.stats.mean_acc_raw), r.stats.mean_gyro_rad_s,
            Eigen::Vector3d::Zero());
  double released_s = -1.0;
  for (double end_s = 1.15; latch.holding() && k < imu.samples.size(); end_s += 0.1) {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
    int n = 0;
    for (; k < imu.samples.size() && seconds(imu.samples[k].t_ns) < end_s; ++k, ++n) {
      acc += r.normaliser.to_m_s2(imu.samples[k].acc_raw);
      gyro += imu.samples[k].gyro_rad_s;
    }
    if (n == 0) continue;
    latch.observe_interval(acc / n, gyro / n);
    if (!latch.holding()) released_s = end_s;
  }
  std::printf(
      "xsens: wheels move at %.2f s, standstill released at %.2f s (%s)\n", wheels_move_s,
      released_s,
      latch.state() == core::StandstillState::kReleasedAcceleration ? "acceleration" : "rotation");
  ASSERT_GT(released_s, 0.0);
  EXPECT_LE(released_s, wheels_move_s + 0.1);
}

}  // namespace
}  // namespace frlio
