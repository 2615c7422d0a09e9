// BoundedQueue, LatencyHistogram, PathBuilder, AnchorExchange.
#include <thread>

#include <gtest/gtest.h>

#include "runtime/anchor_exchange.hpp"
#include "runtime/bounded_queue.hpp"
#include "runtime/latency_histogram.hpp"
#include "runtime/path_builder.hpp"

namespace frlio::runtime {
namespace {

TEST(BoundedQueue, DropsOldestWhenFullAndCounts) {
  BoundedQueue<int> q(3);
  for (int i = 0; i < 5; ++i) q.push(i);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.pushed(), 5u);
  EXPECT_EQ(*q.pop_for(std::chrono::microseconds(0)), 2);
  EXPECT_EQ(*q.pop_for(std::chrono::microseconds(0)), 3);
  EXPECT_EQ(*q.pop_for(std::chrono::microseconds(0)), 4);
  EXPECT_FALSE(q.pop_for(std::chrono::microseconds(100)));
  q.close();
  EXPECT_TRUE(q.closed_and_empty());
}

TEST(BoundedQueue, ProducerConsumerLosesNothingBelowCapacity) {
  BoundedQueue<int> q(100000);
  std::thread producer([&] {
    for (int i = 0; i < 50000; ++i) q.push(i);
    q.close();
  });
  int expected = 0;
  while (true) {
    auto v = q.pop_for(std::chrono::milliseconds(10));
    if (!v) {
      if (q.closed_and_empty()) break;
      continue;
    }
    ASSERT_EQ(*v, expected++);
  }
  producer.join();
  EXPECT_EQ(expected, 50000);
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(LatencyHistogram, NearestRankPercentiles) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.record_ns(i * 1000);  // 1..1000 µs
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.p50_us, 500.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 990.0);
  EXPECT_DOUBLE_EQ(s.p999_us, 999.0);
  EXPECT_DOUBLE_EQ(s.max_us, 1000.0);
  EXPECT_NEAR(s.mean_us, 500.5, 1e-9);
  EXPECT_NEAR(s.stddev_us, std::sqrt((1000.0 * 1000.0 - 1.0) / 12.0), 1e-6);
  const auto bins = h.bins(100.0, 1000.0);
  ASSERT_EQ(bins.size(), 11u);
  EXPECT_EQ(bins[0], 99u);  // 1..99 µs
  EXPECT_EQ(bins[10], 1u);  // 1000 µs
}

TEST(PathBuilder, ThrottlesToRateAndBoundsLength) {
  PathBuilder path(10.0, 5);
  int appended = 0;
  for (int k = 0; k < 200; ++k) {  // 1 s at 200 Hz
    if (path.offer(PathPose{k * 5'000'000LL, Eigen::Vector3d(k, 0, 0), {}})) ++appended;
  }
  EXPECT_EQ(appended, 10);
  EXPECT_EQ(path.poses().size(), 5u);
  EXPECT_EQ(path.poses().back().t_ns, 900'000'000);
}

TEST(AnchorExchange, TakesOnlyNewerVersions) {
  AnchorExchange ex;
  uint64_t seen = 0;
  EXPECT_FALSE(ex.take_if_newer(seen));
  AnchorMessage a;
  a.state.t_ns = 42;
  ex.publish(a);
  auto got = ex.take_if_newer(seen);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->state.t_ns, 42);
  EXPECT_FALSE(ex.take_if_newer(seen));
}

}  // namespace
}  // namespace frlio::runtime
