// The flight layer's row-sparse covariance step equals the estimator's dense one.
#include "flight/sparse_propagation.hpp"

#include <random>

#include <gtest/gtest.h>

#include "core/so3.hpp"

namespace frlio::flight {
namespace {

TEST(SparsePropagation, EqualsTheEstimatorsDenseStep) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  auto vec = [&] { return Eigen::Vector3d(n(rng), n(rng), n(rng)); };
  for (int trial = 0; trial < 20; ++trial) {
    core::NavState x;
    x.R_w_i = core::so3::exp(vec());
    x.p_w_i = vec();
    x.v_w = vec();
    x.b_g = 0.01 * vec();
    x.b_a = 0.1 * vec();
    x.g_w = Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), -9.81);
    core::StateMatrix A;
    for (int r = 0; r < core::kStateDim; ++r)
      for (int c = 0; c < core::kStateDim; ++c) A(r, c) = n(rng);
    const core::StateMatrix P0 = A * A.transpose() * 1e-3 + core::StateMatrix::Identity() * 1e-6;
    const core::ImuInput u{vec(), vec() + Eigen::Vector3d(0, 0, 9.81)};
    core::ImuNoiseParams noise;
    noise.continuous_time = trial % 2 == 0;
    core::NavState x_dense = x, x_sparse = x;
    core::StateMatrix P_dense = P0, P_sparse = P0;
    for (int step = 0; step < 10; ++step) {
      core::propagate_with_covariance(x_dense, P_dense, u, 0.005, noise);
      propagate_with_covariance_sparse(x_sparse, P_sparse, u, 0.005, noise);
    }
    EXPECT_LT((P_sparse - P_dense).cwiseAbs().maxCoeff(), 1e-12 * P_dense.cwiseAbs().maxCoeff());
    EXPECT_EQ(x_sparse.p_w_i, x_dense.p_w_i);
    EXPECT_EQ(x_sparse.R_w_i, x_dense.R_w_i);
    EXPECT_EQ(x_sparse.v_w, x_dense.v_w);
  }
}

}  // namespace
}  // namespace frlio::flight
