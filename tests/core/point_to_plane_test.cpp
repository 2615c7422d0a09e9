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

namespace frlio::core {
namespace {

// The fit's own offset variance at a query point (plane_offset_variance_ratio) against Monte
// Carlo: 8 neighbours at fixed in-plane positions, noise of σ along the normal only (the
// formula's model), the query on the true plane off the centroid.
TEST(PlaneFit, OffsetVarianceRatioMatchesMonteCarlo) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  const double d = -0.7;
  const Eigen::Matrix<double, 3, 2> B = s2::tangent_basis(n);
  const std::vector<Eigen::Vector2d> layout = {{0.0, 0.0},   {0.15, 0.02},   {-0.1, 0.12},
                                               {0.05, -0.2}, {-0.18, -0.05}, {0.2, 0.18},
                                               {0.1, -0.08}, {-0.05, 0.25}};
  const double sigma = 0.01;
  for (const Eigen::Vector2d& q_off :
       {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, -0.1), Eigen::Vector2d(-0.6, 0.4)}) {
    const Eigen::Vector3d q = -d * n + B * q_off;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> N(0.0, sigma);
    double sum2 = 0.0;
    double ratio_sum = 0.0;
    const int trials = 20000;
    for (int t = 0; t < trials; ++t) {
      std::vector<Eigen::Vector3f> pts;
      for (const Eigen::Vector2d& a : layout)
        pts.push_back((-d * n + B * a + N(rng) * n).cast<float>());
      Plane pl;
      ASSERT_TRUE(fit_plane(pts, 0.1, pl));
      const double r = pl.n.dot(q) + pl.d;
      sum2 += r * r;
      ratio_sum += plane_offset_variance_ratio(pl, q);
    }
    const double measured = sum2 / trials / (sigma * sigma);
    const double predicted = ratio_sum / trials;
    EXPECT_NEAR(measured / predicted, 1.0, 0.05)
        << "query offset " << q_off.transpose() << ": measured " << measured << " predicted "
        << predicted;
  }
  // At the centroid only the centroid term remains: 1/k.
  std::vector<Eigen::Vector3f> pts;
  for (const Eigen::Vector2d& a : layout) pts.push_back((-d * n + B * a).cast<float>());
  Plane pl;
  ASSERT_TRUE(fit_plane(pts, 0.1, pl));
  EXPECT_NEAR(plane_offset_variance_ratio(pl, pl.c), 1.0 / 8.0, 1e-12);
}

// The neighbours' variance about their fitted plane: λ_min / (k − 3) is unbiased for noise σ along
// the normal (the fit takes 3 degrees of freedom), zero on an exact plane, and large where the
// "plane" is an edge between two faces.
TEST(PlaneFit, FitVarianceEstimatesTheNeighboursNoise) {
  const Eigen::Vector3d n = Eigen::Vector3d(-0.4, 0.1, 1.0).normalized();
  const double sigma = 0.02;
  double sum = 0.0;
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    Plane pl;
    ASSERT_TRUE(fit_plane(plane_points(n, 0.3, 8, 100 + t, sigma), 0.2, pl));
    sum += pl.fit_variance_m2;
  }
  EXPECT_NEAR(sum / trials / (sigma * sigma), 1.0, 0.03);

  Plane exact;
  ASSERT_TRUE(fit_plane(plane_points(n, 0.3, 8, 5), 0.1, exact));
  EXPECT_LT(exact.fit_variance_m2, 1e-12);

  // A roof edge: four points on each of two faces meeting at 90° along the y axis.
  std::vector<Eigen::Vector3f> edge;
  for (float y : {-0.1f, 0.1f}) {
    for (float s : {0.05f, 0.1f}) {
      edge.emplace_back(-s, y, -s);
      edge.emplace_back(s, y, -s);
    }
  }
  Plane roof;
  ASSERT_TRUE(fit_plane(edge, 0.1, roof));
  EXPECT_GT(std::sqrt(roof.fit_variance_m2), 0.03);  // no plane: cm of model error
}

}  // namespace
}  // namespace frlio::core
