// The iterated update on the synthetic room: a known pose offset is recovered; no map gives no
// update; a floor-only scene reports its degenerate directions.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "core/imu_init.hpp"
#include "core/scan_registration.hpp"
#include "core/so3.hpp"
#include "map/ikd_tree.hpp"
#include "synthetic.hpp"

namespace frlio::core {
namespace {

struct Fixture {
  test::SyntheticConfig cfg;
  test::TrajectoryFn traj = test::wobble_trajectory(100.0);  // static at the start pose
  map::IkdTree tree;
  std::vector<Eigen::Vector3f> scan_l;
  NavState truth;

  Fixture() {
    truth.R_w_i = traj(0).R_w_i;
    truth.p_w_i = traj(0).p_w_i;
    truth.R_i_l = cfg.R_i_l;
    truth.t_i_l = cfg.t_i_l;
    std::vector<Eigen::Vector3f> map_w;
    for (int s = 0; s < 8; ++s) {
      for (const LidarPoint& p : test::make_scan(traj, 0.1 * s, cfg, s).points) {
        const Eigen::Vector3d p_l(p.x_m, p.y_m, p.z_m);
        map_w.push_back((truth.R_w_i * (cfg.R_i_l * p_l + cfg.t_i_l) + truth.p_w_i).cast<float>());
      }
    }
    tree.build(map_w);
    cfg.points_per_scan = 1500;
    for (const LidarPoint& p : test::make_scan(traj, 5.0, cfg, 99).points) {
      scan_l.emplace_back(p.x_m, p.y_m, p.z_m);
    }
  }
};

TEST(Registration, RecoversKnownPoseOffset) {
  Fixture f;
  EstimatorParams params;
  params.max_iteration = 6;
  StateVector offset = StateVector::Zero();
  offset.segment<3>(kIdxP) = Eigen::Vector3d(0.12, -0.08, 0.05);
  offset.segment<3>(kIdxR) = Eigen::Vector3d(0.02, -0.015, 0.04);  // ≈ 2.6°
  NavState x = boxplus(f.truth, offset);
  StateMatrix P = initial_covariance(params.initial_cov);
  RegistrationWorkspace ws;
  const RegistrationOutcome r = register_scan(params, f.tree, f.scan_l, x, P, ws);
  ASSERT_TRUE(r.updated);
  EXPECT_GT(r.effective_points, 1000);
  EXPECT_LT((x.p_w_i - f.truth.p_w_i).norm(), 3e-3);
  EXPECT_LT(so3::log(f.truth.R_w_i.transpose() * x.R_w_i).norm(), 1e-3);
  // The posterior shrinks the pose blocks far below the prior and stays symmetric PD.
  EXPECT_LT((P.block<3, 3>(kIdxP, kIdxP).trace()), 1e-3);
  EXPECT_TRUE(P.isApprox(P.transpose()));
  EXPECT_GT(P.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(r.min_eig_position, params.degeneracy_min_eig_position);
  EXPECT_GT(r.min_eig_rotation, params.degeneracy_min_eig_rotation);
}

TEST(Registration, EmptyMapGivesNoUpdateAndLeavesState) {
  Fixture f;
  map::IkdTree empty;
  EstimatorParams params;
  NavState x = f.truth;
  StateMatrix P = StateMatrix::Identity();
  RegistrationWorkspace ws;
  const RegistrationOutcome r = register_scan(params, empty, f.scan_l, x, P, ws);
  EXPECT_FALSE(r.updated);
  EXPECT_EQ(r.effective_points, 0);
  EXPECT_EQ(x.p_w_i, f.truth.p_w_i);
  EXPECT_TRUE(P.isIdentity(0));
}

TEST(Registration, FloorOnlySceneIsDegenerateInPlane) {
  // Map and scan are a single floor: translation along x/y and yaw are unobservable.
  std::vector<Eigen::Vector3f> floor;
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) floor.emplace_back(0.25f * i, 0.25f * j, 0.0f);
  map::IkdTree tree;
  tree.build(floor);
  NavState x;
  x.p_w_i = {0.0, 0.0, 1.5};
  std::vector<Eigen::Vector3f> scan;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) scan.emplace_back(0.3f * i + 0.01f, 0.3f * j, -1.5f);
  EstimatorParams params;
  StateMatrix P = initial_covariance(params.initial_cov);
  RegistrationWorkspace ws;
  const RegistrationOutcome r = register_scan(params, tree, scan, x, P, ws);
  ASSERT_TRUE(r.updated);
  EXPECT_LT(r.min_eig_position, 1e-6);
  EXPECT_LT(r.min_eig_rotation, 1e-6);
  EXPECT_NEAR(x.p_w_i.z(), 1.5, 1e-3);
}

}  // namespace
}  // namespace frlio::core
