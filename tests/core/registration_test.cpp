// The iterated update on the synthetic room: a known pose offset is recovered; no map gives no
// update; a floor-only scene reports its degenerate directions.
#include <cmath>
#include <random>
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

// With plane_fit_variance each residual's variance grows by its neighbours' scatter about their
// plane. A room mapped with σ = 2 cm of noise along each wall's normal, registered by a noise-free
// scan at the true pose: every fused point's weight is 1 / (1 + scatter / laser_point_cov), so the
// position information (unit normals) falls to the mean weight. The scatter is somewhat below σ²
// (k-NN picks the neighbours nearest the query, so nearest its plane); a noise-free map keeps
// nearly all its information (only the fits across the room's edges lose some).
TEST(Registration, FitVarianceWeighsNoisyNeighbourhoodsLess) {
  const double sigma = 0.02;
  const auto room = [](double noise, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> N(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Eigen::Vector3f> pts;
    const Eigen::Vector3d half(4.0, 4.0, 2.0);
    for (int axis = 0; axis < 3; ++axis) {
      for (double side : {-1.0, 1.0}) {
        for (int i = 0; i < 3000; ++i) {
          Eigen::Vector3d p(half.x() * u(rng), half.y() * u(rng), half.z() * u(rng));
          p(axis) = side * half(axis) + noise * N(rng);
          pts.push_back(p.cast<float>());
        }
      }
    }
    return pts;
  };
  const std::vector<Eigen::Vector3f> scan = room(0.0, 2);  // body frame = world frame
  struct Result {
    double information = 0.0;  // trace of the posterior's inverse position block
    double mean_weight = 0.0;  // over fused points, from their fits
    double mean_scatter = 0.0;
  };
  const auto run = [&](const std::vector<Eigen::Vector3f>& map_w, bool fit_variance) {
    map::IkdTree tree;
    tree.build(map_w);
    EstimatorParams params;
    params.plane_fit_variance = fit_variance;
    NavState x;
    x.R_i_l.setIdentity();
    x.t_i_l.setZero();
    StateMatrix P = initial_covariance(params.initial_cov);
    RegistrationWorkspace ws;
    EXPECT_TRUE(register_scan(params, tree, scan, x, P, ws).updated);
    EXPECT_LT(x.p_w_i.norm(), 5e-3);
    Result r;
    r.information = P.block<3, 3>(kIdxP, kIdxP).inverse().trace();
    int fused = 0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (ws.selected[i] == 0) continue;
      ++fused;
      r.mean_weight += 1.0 / (1.0 + ws.planes[i].fit_variance_m2 / params.laser_point_cov);
      r.mean_scatter += ws.planes[i].fit_variance_m2;
    }
    r.mean_weight /= fused;
    r.mean_scatter /= fused;
    return r;
  };
  const std::vector<Eigen::Vector3f> noisy = room(sigma, 1);
  const Result off = run(noisy, false);
  const Result on = run(noisy, true);
  EXPECT_GT(on.mean_scatter, 0.6 * sigma * sigma);
  EXPECT_LT(on.mean_scatter, 1.0 * sigma * sigma);
  EXPECT_NEAR(on.information / off.information, on.mean_weight, 0.01);
  EXPECT_LT(on.information / off.information, 0.85);
  const std::vector<Eigen::Vector3f> exact = room(0.0, 1);
  EXPECT_GT(run(exact, true).information / run(exact, false).information, 0.97);
}

}  // namespace
}  // namespace frlio::core
