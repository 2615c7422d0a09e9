// Plane fit and the point-to-plane Jacobian against finite differences.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/point_to_plane.hpp"
#include "core/s2.hpp"
#include "core/so3.hpp"

namespace frlio::core {
namespace {

std::vector<Eigen::Vector3f> plane_points(const Eigen::Vector3d& n, double d, int count,
                                          uint64_t seed, double noise = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::Vector3d nn = n.normalized();
  const Eigen::Matrix<double, 3, 2> B = s2::tangent_basis(nn);
  std::vector<Eigen::Vector3f> out;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d p = -d * nn + B * Eigen::Vector2d(u(rng), u(rng)) + noise * N(rng) * nn;
    out.push_back(p.cast<float>());
  }
  return out;
}

TEST(PlaneFit, RecoversPlanesIncludingThroughTheOrigin) {
  for (double d : {0.0, -0.001, 2.5, -40.0}) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.4, 0.85).normalized();
    Plane pl;
    ASSERT_TRUE(fit_plane(plane_points(n, d, 5, 1), 0.1, pl)) << d;
    const double sign = pl.n.dot(n) > 0 ? 1.0 : -1.0;
    EXPECT_LT((sign * pl.n - n).norm(), 1e-5) << d;
    EXPECT_NEAR(sign * pl.d, d, 1e-4 * (1.0 + std::abs(d))) << d;
  }
}

TEST(PlaneFit, RejectsOutliersCollinearAndTooFew) {
  Plane pl;
  auto pts = plane_points(Eigen::Vector3d::UnitZ(), 1.0, 5, 2);
  pts[3].z() += 0.5f;  // 0.5 m off: not a plane at 0.1 m
  EXPECT_FALSE(fit_plane(pts, 0.1, pl));
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(float(i) * 0.3f, 0.0f, 1.0f);
  EXPECT_FALSE(fit_plane(line, 0.1, pl));
  EXPECT_FALSE(fit_plane(std::span<const Eigen::Vector3f>(pts.data(), 2), 0.1, pl));
}

TEST(PointToPlane, JacobianMatchesFiniteDifferences) {
  NavState x;
  x.p_w_i = {1.0, 2.0, -0.5};
  x.R_w_i = so3::exp(Eigen::Vector3d(0.4, -0.2, 1.0));
  x.R_i_l = so3::exp(Eigen::Vector3d(0.05, 0.1, -0.02));
  x.t_i_l = {0.1, -0.05, 0.2};
  Plane pl;
  pl.n = Eigen::Vector3d(0.2, 0.7, -0.3).normalized();
  pl.d = 0.8;
  const Eigen::Vector3d p_l(3.0, -1.0, 0.7);
  const auto h = point_to_plane_jacobian(x, p_l, pl.n, true);
  for (int k = 0; k < kStateDim; ++k) {
    const StateVector e = StateVector::Unit(k) * 1e-6;
    const double num = (point_to_plane_residual(boxplus(x, e), p_l, pl) -
                        point_to_plane_residual(boxplus(x, -e), p_l, pl)) /
                       2e-6;
    const double ana = k < kMeasDim ? h[k] : 0.0;
    EXPECT_NEAR(ana, num, 1e-8) << "column " << k;
  }
  const auto h_fixed = point_to_plane_jacobian(x, p_l, pl.n, false);
  EXPECT_TRUE(h_fixed.head<6>().isApprox(h.head<6>()));
  EXPECT_TRUE(h_fixed.tail<6>().isZero(0));
}

}  // namespace
}  // namespace frlio::core
