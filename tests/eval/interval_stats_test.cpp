// Interval statistics and histograms on crafted stamps.
#include "eval/interval_stats.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace frlio::eval {
namespace {

TEST(IntervalStats, CraftedStamps) {
  // Stamps 0, 5, 10, 20, 25 ms → intervals 5, 5, 10, 5 ms.
  const std::vector<int64_t> stamps = {0, 5'000'000, 10'000'000, 20'000'000, 25'000'000};
  const IntervalStats s = compute_interval_stats(stamps);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean_ms, 6.25);
  EXPECT_NEAR(s.std_ms, std::sqrt(4.6875), 1e-12);  // (3·1.25² + 3.75²)/4
  EXPECT_DOUBLE_EQ(s.p50_ms, 5.0);
  EXPECT_NEAR(s.p99_ms, 9.85, 1e-12);  // rank 0.99·3 = 2.97 → 5 + 0.97·5
  EXPECT_DOUBLE_EQ(s.max_ms, 10.0);
  EXPECT_DOUBLE_EQ(s.min_ms, 5.0);
  EXPECT_DOUBLE_EQ(s.rate_hz, 160.0);
  EXPECT_EQ(s.non_increasing, 0u);
}

TEST(IntervalStats, BackwardAndRepeatedStampsAreCounted) {
  const std::vector<int64_t> stamps = {0, 10, 10, 5, 20};
  const IntervalStats s = compute_interval_stats(stamps);
  EXPECT_EQ(s.non_increasing, 2u);
  EXPECT_DOUBLE_EQ(s.min_ms, -5e-6);
  EXPECT_EQ(compute_interval_stats(std::vector<int64_t>{1}).count, 0u);
}

TEST(Histogram, BinsAndClamping) {
  const std::vector<double> v = {0.1, 0.9, 1.0, 2.5, 99.0, -1.0};
  const Histogram h = make_histogram(v, 0.0, 3.0, 1.0);
  ASSERT_EQ(h.counts.size(), 3u);
  EXPECT_EQ(h.counts[0], 3u);  // 0.1, 0.9, −1 (clamped)
  EXPECT_EQ(h.counts[1], 1u);  // 1.0
  EXPECT_EQ(h.counts[2], 2u);  // 2.5, 99 (clamped)
  EXPECT_THROW(make_histogram(v, 0.0, 1e9, 1.0), std::invalid_argument);
  EXPECT_THROW(make_histogram(v, 0.0, 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::eval
