// Trajectories: derivatives vs finite differences, flatness body rates, rest phase, envelopes of
// speed/tilt/yaw rate, and clearance inside every scene.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sim/scenes.hpp"
#include "sim/trajectories.hpp"

namespace frlio::sim {
namespace {

using Eigen::Vector3d;

TEST(SimTrajectory, SmoothstepDerivativesMatchFiniteDifferencesAndVanishAtEnds) {
  const double h = 1e-5;
  for (double t : {0.1, 0.37, 0.5, 0.81, 0.99}) {
    const Jet j = smoothstep_jet(t, 0.0, 1.0);
    for (int k = 0; k < 4; ++k) {
      const double fd = (smoothstep_jet(t + h, 0, 1)[k] - smoothstep_jet(t - h, 0, 1)[k]) / (2 * h);
      EXPECT_NEAR(j[k + 1], fd, 1e-5 * (1 + std::abs(fd))) << "t " << t << " order " << k + 1;
    }
  }
  EXPECT_DOUBLE_EQ(smoothstep_jet(0.5, 0, 1)[0], 0.5);
  // C⁴ at both ends: the k-th derivative vanishes like u^(5-k) (leading term 126·5!/(5-k)!).
  for (double u : {1e-3, 1e-4}) {
    for (double t : {u, 1 - u}) {
      const Jet j = smoothstep_jet(t, 0, 1);
      for (int k = 1; k <= 4; ++k) {
        const double fact = k == 1 ? 5 : (k == 2 ? 20 : (k == 3 ? 60 : 120));
        EXPECT_LT(std::abs(j[k]), 1.01 * 126 * fact * std::pow(u, 5 - k) + 1e-11) << k;
      }
    }
  }
  // The time warp integrates the step: derivatives vs finite differences, rate 1 after the blend.
  for (double t : {-0.5, 0.2, 0.5, 0.93, 1.7}) {
    const Jet w = time_warp_jet(t, 0.0, 1.0);
    for (int k = 0; k < 4; ++k) {
      const double fd = (time_warp_jet(t + h, 0, 1)[k] - time_warp_jet(t - h, 0, 1)[k]) / (2 * h);
      EXPECT_NEAR(w[k + 1], fd, 1e-5 * (1 + std::abs(fd))) << "t " << t << " order " << k + 1;
    }
  }
  EXPECT_NEAR(time_warp_jet(1.0, 0, 1)[0], 0.5, 1e-12);  // ∫₀¹ S = 1/2 by symmetry
  EXPECT_NEAR(time_warp_jet(1.0 - 1e-9, 0, 1)[0], 0.5, 1e-8);
  // Time scaling: a 2 s step has half the slope.
  EXPECT_NEAR(smoothstep_jet(1.0, 0, 2)[1], 0.5 * smoothstep_jet(0.5, 0, 1)[1], 1e-12);
}

class EveryTrajectory : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTrajectory, PositionDerivativesMatchFiniteDifferences) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory(GetParam(), spec.volume, 30.0);
  const double h = 1e-4;
  for (double t = 0.3; t < 30; t += 1.37) {
    for (int k = 0; k < 4; ++k) {
      const Vector3d fd =
          (tr.position_derivative(t + h, k) - tr.position_derivative(t - h, k)) / (2 * h);
      const Vector3d an = tr.position_derivative(t, k + 1);
      EXPECT_LT((fd - an).norm(), 2e-6 * (1 + an.norm())) << GetParam() << " t " << t << " k " << k;
    }
  }
}

TEST_P(EveryTrajectory, BodyRateMatchesFiniteDifferenceOfAttitude) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory(GetParam(), spec.volume, 30.0);
  const double h = 1e-5;
  for (double t = 0.5; t < 30; t += 0.91) {
    const TruthState s = tr.state(t);
    const Eigen::Matrix3d Rm = tr.state(t - h).R_w_i, Rp = tr.state(t + h).R_w_i;
    const Eigen::AngleAxisd aa(Rm.transpose() * Rp);
    const Vector3d fd = aa.angle() * aa.axis() / (2 * h);
    EXPECT_LT((fd - s.omega_i).norm(), 1e-6 * (1 + s.omega_i.norm())) << GetParam() << " t " << t;
    // Flatness: body z along the thrust (a − g), heading from yaw, orthonormal.
    const Vector3d f = s.a_w + Vector3d(0, 0, kGravity_m_s2);
    EXPECT_LT((s.R_w_i.col(2) - f.normalized()).norm(), 1e-12);
    EXPECT_LT((s.R_w_i.transpose() * s.R_w_i - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(s.R_w_i.col(1).dot(Vector3d(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0)), 0.0,
                1e-12);
    EXPECT_GT(s.R_w_i.col(0).dot(Vector3d(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0)), 0.0);
    // Pose-only path equals the full state.
    Eigen::Matrix3d R;
    Vector3d p;
    tr.pose(t, R, p);
    EXPECT_LT((R - s.R_w_i).norm(), 1e-12);
    EXPECT_LT((p - s.p_w_i).norm(), 1e-12);
  }
}

TEST_P(EveryTrajectory, StartsTrulyStaticForTwoSeconds) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory(GetParam(), spec.volume, 30.0);
  EXPECT_GE(tr.static_until_s(), 2.0);
  const TruthState s0 = tr.state(0.0);
  for (double t = 0.0; t <= tr.static_until_s(); t += 0.05) {
    const TruthState s = tr.state(t);
    EXPECT_EQ(s.v_w.norm(), 0.0);
    EXPECT_EQ(s.a_w.norm(), 0.0);
    EXPECT_EQ(s.omega_i.norm(), 0.0);
    EXPECT_EQ((s.p_w_i - s0.p_w_i).norm(), 0.0);
  }
  // ... and then it moves.
  double max_speed = 0;
  for (double t = tr.static_until_s(); t < 30; t += 0.1)
    max_speed = std::max(max_speed, tr.state(t).v_w.norm());
  EXPECT_GT(max_speed, 0.05);
}

TEST_P(EveryTrajectory, StaysInsideEveryScene) {
  for (const auto& scene : scene_names()) {
    const SceneSpec spec = make_scene(scene);
    const Trajectory tr = make_trajectory(GetParam(), spec.volume, 30.0);
    double min_clear = 1e9;
    for (double t = 0; t <= 30; t += 0.02) {
      min_clear = std::min(min_clear, spec.scene.clearance(tr.state(t).p_w_i));
    }
    // takeoff_land stands on the floor (IMU 0.12 m above it); everything else keeps 0.5 m.
    const double need = GetParam() == "takeoff_land" ? 0.1 : 0.5;
    EXPECT_GT(min_clear, need) << GetParam() << " in " << scene;
  }
}

INSTANTIATE_TEST_SUITE_P(All, EveryTrajectory, ::testing::ValuesIn(trajectory_names()));

struct Envelope {
  double max_speed = 0, max_tilt_deg = 0, max_yaw_rate_deg = 0;
};

Envelope envelope_of(const std::string& name) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory(name, spec.volume, 40.0);
  Envelope e;
  for (double t = 0; t <= 40; t += 0.005) {
    const TruthState s = tr.state(t);
    e.max_speed = std::max(e.max_speed, s.v_w.norm());
    e.max_tilt_deg = std::max(e.max_tilt_deg, std::acos(s.R_w_i(2, 2)) * 180 / M_PI);
    e.max_yaw_rate_deg = std::max(e.max_yaw_rate_deg, std::abs(s.yaw_rate_rad_s) * 180 / M_PI);
  }
  return e;
}

TEST(SimTrajectory, ManoeuvreEnvelopesAsSpecified) {
  const Envelope f8 = envelope_of("figure8");
  EXPECT_GE(f8.max_speed, 1.0);
  EXPECT_LE(f8.max_speed, 2.0);
  const Envelope yaw = envelope_of("yaw_sweep");
  EXPECT_NEAR(yaw.max_yaw_rate_deg, 180.0, 2.0);
  const Envelope agg = envelope_of("aggressive");
  EXPECT_GE(agg.max_speed, 2.9);
  EXPECT_LE(agg.max_speed, 3.5);
  EXPECT_GE(agg.max_tilt_deg, 27.0);
  EXPECT_LE(agg.max_tilt_deg, 35.0);
  const Envelope hover = envelope_of("hover");
  EXPECT_LT(hover.max_speed, 0.2);
  // takeoff_land: starts and ends on the ground, hovers at the volume centre height.
  const SceneSpec spec = make_scene("arena");
  const Trajectory tl = make_trajectory("takeoff_land", spec.volume, 20.0);
  EXPECT_NEAR(tl.state(0).p_w_i.z(), spec.volume.ground_z_m, 1e-12);
  EXPECT_NEAR(tl.state(20).p_w_i.z(), spec.volume.ground_z_m, 1e-12);
  EXPECT_NEAR(tl.state(10).p_w_i.z(), spec.volume.center_w.z(), 0.1);
  EXPECT_THROW(make_trajectory("takeoff_land", spec.volume, 8.0), std::invalid_argument);
  EXPECT_THROW(make_trajectory("loop", spec.volume, 8.0), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::sim
