// The gravity-aligned output frame: level_rotation itself, and ForwardPropagator outputs in it.
#include "flight/level_frame.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/so3.hpp"
#include "flight/forward_propagator.hpp"

namespace frlio::flight {
namespace {

constexpr double kG = 9.80665;

TEST(LevelRotation, TakesGravityToMinusZAboutAHorizontalAxis) {
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -1, 0), Eigen::Vector3d(1, 1, 0.5)}) {
    for (const double tilt : {1e-4, 0.01, 0.3, 2.5}) {
      const Eigen::Vector3d g =
          Eigen::AngleAxisd(tilt, axis.normalized()) * Eigen::Vector3d(0, 0, -kG);
      const Eigen::Matrix3d W = level_rotation(g);
      EXPECT_NEAR((W.transpose() * W - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(W.determinant(), 1.0, 1e-12);
      EXPECT_NEAR((W * g - Eigen::Vector3d(0, 0, -g.norm())).norm(), 0.0, 1e-9 * kG);
      // The smallest such rotation: its angle is the tilt of g and its axis is horizontal, so a
      // level vehicle's heading is kept.
      const Eigen::Vector3d w = core::so3::log(W);
      EXPECT_NEAR(w.norm(), std::acos(-g.normalized().z()), 1e-9);
      if (w.norm() > 1e-9) {
        EXPECT_NEAR(w.normalized().z(), 0.0, 1e-9);
      }
    }
  }
}

TEST(LevelRotation, IdentityForALevelZeroOrNonFiniteGravity) {
  EXPECT_TRUE(level_rotation(Eigen::Vector3d(0, 0, -kG)).isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(level_rotation(Eigen::Vector3d::Zero()).isIdentity());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(level_rotation(Eigen::Vector3d(nan, 0, -kG)).isIdentity());
}

// A moving, rotating anchor whose map frame is tilted by 10 mrad against the gravity it learned.
struct TiltedRun {
  FlightOutput out;
  Eigen::Matrix3d W;
};

TiltedRun run(bool level) {
  FlightParams p;
  p.alpha = 1.0;
  p.level_output = level;
  ForwardPropagator prop(p, {});
  core::NavState x;
  x.t_ns = 0;
  x.p_w_i = Eigen::Vector3d(3.0, -2.0, 1.5);
  x.v_w = Eigen::Vector3d(1.0, 0.5, -0.2);
  x.R_w_i = core::so3::exp(Eigen::Vector3d(0.1, -0.2, 0.7));
  x.g_w = Eigen::AngleAxisd(0.01, Eigen::Vector3d(0.6, 0.8, 0)) * Eigen::Vector3d(0, 0, -kG);
  core::StateMatrix P = core::StateMatrix::Identity() * 1e-4;
  P(0, 0) = 4e-4;  // an anisotropic position block, so its rotation shows
  prop.set_anchor(x, P, core::AccelNormaliser());
  std::optional<FlightOutput> out;
  for (int k = 1; k <= 40; ++k) {
    core::ImuSample s;
    s.t_ns = k * 5'000'000;
    s.gyro_rad_s = Eigen::Vector3d(0.2, -0.1, 0.3);
    s.acc_raw = x.R_w_i.transpose() * -x.g_w + Eigen::Vector3d(0.1, 0.0, 0.2);
    out = prop.on_imu(s);
  }
  return {*out, level_rotation(x.g_w)};
}

TEST(LevelOutput, PoseAndWorldVelocityAreRotatedBodyValuesAreNot) {
  const TiltedRun map = run(false);
  const TiltedRun world = run(true);
  const Eigen::Matrix3d& W = world.W;
  EXPECT_NEAR(core::so3::log(W).norm(), 0.01, 1e-9);
  EXPECT_NEAR((world.out.p_w_i_raw - W * map.out.p_w_i_raw).norm(), 0.0, 1e-12);
  EXPECT_NEAR((world.out.v_w_raw - W * map.out.v_w_raw).norm(), 0.0, 1e-12);
  EXPECT_NEAR(world.out.q_w_i_raw.angularDistance(Eigen::Quaterniond(W) * map.out.q_w_i_raw), 0.0,
              1e-12);
  // The filtered values too (the filter only sees body increments and the rotated pose).
  EXPECT_NEAR((world.out.p_w_i - W * map.out.p_w_i).norm(), 0.0, 1e-9);
  EXPECT_NEAR(world.out.q_w_i.angularDistance(Eigen::Quaterniond(W) * map.out.q_w_i), 0.0, 1e-9);
  // Body twist: the same in both frames.
  EXPECT_NEAR((world.out.v_i_raw - map.out.v_i_raw).norm(), 0.0, 1e-12);
  EXPECT_NEAR((world.out.v_i - map.out.v_i).norm(), 0.0, 1e-12);
  EXPECT_NEAR((world.out.omega_i - map.out.omega_i).norm(), 0.0, 1e-12);
  EXPECT_NEAR((world.out.twist_covariance - map.out.twist_covariance).norm(), 0.0, 1e-15);
  // Pose covariance: each world-frame block rotated by W.
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.block<3, 3>(0, 0) = W;
  J.block<3, 3>(3, 3) = W;
  EXPECT_NEAR((world.out.pose_covariance - J * map.out.pose_covariance * J.transpose()).norm(), 0.0,
              1e-15);
  EXPECT_GT((world.out.pose_covariance - map.out.pose_covariance).norm(), 1e-8);
  // The specific force of rest, in body axes, points straight up in the level world frame; in the
  // map frame it is tilted by the map's 10 mrad.
  const Eigen::Vector3d g_map =
      Eigen::AngleAxisd(0.01, Eigen::Vector3d(0.6, 0.8, 0)) * Eigen::Vector3d(0, 0, -kG);
  const Eigen::Vector3d f_body = map.out.q_w_i_raw.inverse() * -g_map;
  EXPECT_NEAR((world.out.q_w_i_raw * f_body).normalized().z(), 1.0, 1e-12);
  EXPECT_NEAR((map.out.q_w_i_raw * f_body).normalized().z(), std::cos(0.01), 1e-12);
}

}  // namespace
}  // namespace frlio::flight
