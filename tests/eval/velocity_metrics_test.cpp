// Body-velocity reference from mocap, per-axis RMSE, filter noise and peak-to-peak.
#include "eval/velocity_metrics.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;
using testing::pose;
using testing::yaw;

// Cubic position, constant yaw rate: the SG derivative is exact, so v_b = R(t)ᵀ ṗ(t) exactly.
Eigen::Vector3d position(double t) {
  return {0.5 * t * t - 0.1 * t * t * t, 2.0 * t, 0.3 * t * t};
}
Eigen::Vector3d rate(double t) {
  return {t - 0.3 * t * t, 2.0, 0.6 * t};
}

std::vector<PoseSample> mocap() {
  std::vector<PoseSample> gt;
  for (int k = 0; k <= 400; ++k)
    gt.push_back(pose(k * 0.01, position(k * 0.01), yaw(0.5 * k * 0.01)));
  return gt;
}

TEST(VelocityMetrics, MocapBodyVelocityIsRotatedSavitzkyGolayDerivative) {
  const auto gt = mocap();
  const auto v = mocap_body_velocity(gt, {});
  for (size_t k = 0; k < gt.size(); ++k) {
    const double t = k * 0.01;
    const Eigen::Vector3d expected = yaw(0.5 * t).conjugate() * rate(t);
    EXPECT_LT((v[k].v_b - expected).norm(), 1e-8) << k;
  }
}

TEST(VelocityMetrics, ConstantBiasGivesThatRmsePerAxis) {
  const auto gt = mocap();
  const auto ref = mocap_body_velocity(gt, {});
  std::vector<VelocitySample> est;
  for (int k = 0; k < 800; ++k) {  // 200 Hz estimate stamps
    const double t = k * 0.005;
    est.push_back({ns(t), yaw(0.5 * t).conjugate() * rate(t) + Eigen::Vector3d(0.1, 0.0, -0.2)});
  }
  const VelocityResult r = compare_velocity(est, ref, 0, ns(0.1), "mocap-savgol");
  EXPECT_EQ(r.count, 800u);  // 0 .. 3.995 s, all inside the gt span
  // Linear interpolation of the reference between 10 ms samples adds O(h²·v̈) error: < 1e-4.
  EXPECT_NEAR(r.rmse_mps.x(), 0.1, 1e-4);
  EXPECT_NEAR(r.rmse_mps.y(), 0.0, 1e-4);
  EXPECT_NEAR(r.rmse_mps.z(), 0.2, 1e-4);
  EXPECT_NEAR(r.mean_error_mps.z(), -0.2, 1e-4);
}

TEST(VelocityMetrics, FilterNoiseIsStdOfRawMinusFiltered) {
  std::vector<VelocitySample> filtered, raw;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d v(1.0, -2.0, 0.5 * k / 1000.0);
    const double s = (k % 2 == 0) ? 1.0 : -1.0;
    filtered.push_back({ns(k * 0.005), v});
    raw.push_back({ns(k * 0.005), v + Eigen::Vector3d(0.05 * s, 0.0, 0.11 * s)});
  }
  const FilterNoiseResult r = filter_noise(filtered, raw);
  EXPECT_EQ(r.count, 1000u);
  EXPECT_NEAR(r.removed_std_mps.x(), 0.05, 1e-12);
  EXPECT_NEAR(r.removed_std_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.removed_std_mps.z(), 0.11, 1e-12);
  EXPECT_NEAR(r.filtered_peak_to_peak_mps.z(), 0.5 * 999 / 1000.0, 1e-12);
  EXPECT_NEAR(r.raw_peak_to_peak_mps.x(), 0.1, 1e-12);
}

TEST(VelocityMetrics, PeakToPeakSkipsNaN) {
  const std::vector<Eigen::Vector3d> v = {{1, 2, 3}, {-1, std::nan(""), 5}, {0, 4, 4}};
  EXPECT_EQ(peak_to_peak(v), Eigen::Vector3d(2, 2, 2));
}

}  // namespace
}  // namespace frlio::eval
