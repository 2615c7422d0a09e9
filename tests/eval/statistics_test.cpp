// Summary statistics against hand-computed values.
#include "eval/statistics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace frlio::eval {
namespace {

TEST(Statistics, HandComputedMoments) {
  const std::vector<double> v = {4, 1, 3, 2};
  const ErrorStats s = compute_stats(v);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population σ, as numpy / evo
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
}

TEST(Statistics, NanSkippedAndEmptyIsZero) {
  const std::vector<double> v = {std::nan(""), 2.0};
  EXPECT_EQ(compute_stats(v).count, 1u);
  EXPECT_DOUBLE_EQ(compute_stats(v).rmse, 2.0);
  EXPECT_EQ(compute_stats(std::vector<double>{}).count, 0u);
}

TEST(Statistics, PercentileInterpolatesLinearly) {
  const std::vector<double> v = {10, 20, 30, 40, 50};
  EXPECT_DOUBLE_EQ(percentile(v, 0), 10);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 50);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 30);
  EXPECT_DOUBLE_EQ(percentile(v, 90), 46);  // rank 3.6 → 40 + 0.6·10
  EXPECT_THROW(percentile(v, 101), std::invalid_argument);
  EXPECT_TRUE(std::isnan(percentile(std::vector<double>{}, 50)));
}

}  // namespace
}  // namespace frlio::eval
