// Savitzky–Golay derivative: exact on cubics, classical taps on uniform data, gaps.
#include "eval/savitzky_golay.hpp"

#include <random>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;

Eigen::Vector3d cubic(double t) {
  return {1.0 + 2.0 * t - 0.5 * t * t + 0.25 * t * t * t, -3.0 + 0.1 * t * t * t,
          0.5 - t + 2.0 * t * t};
}
Eigen::Vector3d cubic_rate(double t) {
  return {2.0 - t + 0.75 * t * t, 0.3 * t * t, -1.0 + 4.0 * t};
}

TEST(SavitzkyGolay, ExactOnCubicsUniformSamplingIncludingEnds) {
  std::vector<int64_t> t;
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k < 300; ++k) {  // 100 Hz, 3 s
    t.push_back(ns(k * 0.01));
    x.push_back(cubic(k * 0.01));
  }
  const auto v = savgol_derivative(t, x);  // 21 taps, order 3
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_LT((v[k] - cubic_rate(k * 0.01)).norm(), 1e-8) << "k=" << k;
  }
}

TEST(SavitzkyGolay, ExactOnCubicsWithJitteredStamps) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  std::vector<int64_t> t;
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k < 200; ++k) {
    const double ts = k * 0.01 + jitter(rng);
    t.push_back(ns(ts));
    x.push_back(cubic(static_cast<double>(t.back()) * 1e-9));
  }
  const auto v = savgol_derivative(t, x);
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_LT((v[k] - cubic_rate(static_cast<double>(t[k]) * 1e-9)).norm(), 1e-7) << "k=" << k;
  }
}

TEST(SavitzkyGolay, UniformCentredFitIsTheClassicalSymmetricFilter) {
  // 5 taps, order 2: derivative taps (−2, −1, 0, 1, 2)/(10 h). An impulse at j shows them.
  const double h = 0.01;
  std::vector<int64_t> t;
  std::vector<Eigen::Vector3d> x(21, Eigen::Vector3d::Zero());
  for (int k = 0; k < 21; ++k) t.push_back(ns(k * h));
  x[10] = Eigen::Vector3d(1, 0, 0);
  const auto v = savgol_derivative(t, x, {5, 2, ns(1.0)});
  // v[k] = Σ_m c_m x[k+m] with c_m = m/(10h): the impulse at 10 contributes c_{10−k}.
  EXPECT_NEAR(v[8].x(), 2.0 / (10 * h), 1e-9);
  EXPECT_NEAR(v[9].x(), 1.0 / (10 * h), 1e-9);
  EXPECT_NEAR(v[10].x(), 0.0, 1e-9);
  EXPECT_NEAR(v[11].x(), -1.0 / (10 * h), 1e-9);
  EXPECT_NEAR(v[12].x(), -2.0 / (10 * h), 1e-9);
  EXPECT_NEAR(v[13].x(), 0.0, 1e-9);
}

TEST(SavitzkyGolay, WindowsAcrossAGapAreNaNAndBadInputThrows) {
  std::vector<int64_t> t;
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k < 60; ++k) {
    const double ts = k * 0.01 + (k >= 30 ? 1.0 : 0.0);  // 1 s gap after sample 29
    t.push_back(ns(ts));
    x.push_back(cubic(ts));
  }
  const auto v = savgol_derivative(t, x);
  EXPECT_TRUE(v[0].allFinite());
  EXPECT_FALSE(v[29].allFinite());
  EXPECT_FALSE(v[30].allFinite());
  EXPECT_TRUE(v[59].allFinite());
  EXPECT_LT((v[59] - cubic_rate(static_cast<double>(t[59]) * 1e-9)).norm(), 1e-8);
  std::vector<int64_t> bad_t = {0, 2, 1};
  std::vector<Eigen::Vector3d> bad_x(3, Eigen::Vector3d::Zero());
  EXPECT_THROW(savgol_derivative(bad_t, bad_x), std::invalid_argument);
  EXPECT_THROW(savgol_derivative(t, x, {20, 3, ns(1)}), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::eval
