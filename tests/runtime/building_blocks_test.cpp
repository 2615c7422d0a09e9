// BoundedQueue, LatencyHistogram, PathBuilder, AnchorExchange, ChunkedVector, CPU pinning, the
// IMU thread's polling wait.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/anchor_exchange.hpp"
#include "runtime/bounded_queue.hpp"
#include "runtime/chunked_vector.hpp"
#include "runtime/cpu_keep_awake.hpp"
#include "runtime/flight_runtime.hpp"
#include "runtime/latency_histogram.hpp"
#include "runtime/path_builder.hpp"
#include "runtime/realtime_threads.hpp"
#include "runtime/run_report.hpp"
#include "runtime/running_moments.hpp"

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

TEST(BoundedQueue, TryPopAndTheLockFreeHint) {
  BoundedQueue<int> q(4);
  EXPECT_FALSE(q.maybe_has_items());
  EXPECT_FALSE(q.try_pop());
  q.push(7);
  EXPECT_TRUE(q.maybe_has_items());
  EXPECT_EQ(*q.try_pop(), 7);
  EXPECT_FALSE(q.maybe_has_items());
}

TEST(BoundedQueue, WakeEndsAWaitWithoutAnElementAndKeepsWhatIsQueued) {
  BoundedQueue<int> q(8);
  // A wake() with nobody waiting ends the next wait at once, without an element.
  q.wake();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.pop_for(std::chrono::seconds(30)).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  // A waiting consumer is woken by another thread, long before its timeout.
  std::optional<int> got = 42;
  std::thread consumer([&] { got = q.pop_for(std::chrono::seconds(30)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto t1 = std::chrono::steady_clock::now();
  q.wake();
  consumer.join();
  EXPECT_FALSE(got.has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(20));
  // Elements queued when woken are still delivered, in order, and the wake is used up.
  q.push(1);
  q.wake();
  q.push(2);
  EXPECT_EQ(q.pop_for(std::chrono::seconds(1)), std::optional<int>(1));
  EXPECT_EQ(q.pop_for(std::chrono::seconds(1)), std::optional<int>(2));
  EXPECT_FALSE(q.pop_for(std::chrono::milliseconds(10)).has_value());  // a timeout, not a wake
  EXPECT_EQ(q.pushed(), 2u);
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(CpuPinning, ScopedPinRunsOnTheCpuAndRestoresTheSetAfter) {
  cpu_set_t before;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(before), &before), 0);
  int last = -1;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &before)) last = cpu;
  }
  ASSERT_GE(last, 0);
  EXPECT_EQ(last_allowed_cpu(), last);
  {
    const ScopedCpuPin pin(last);
    ASSERT_TRUE(pin.active());
    EXPECT_EQ(sched_getcpu(), last);
    cpu_set_t during;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(during), &during), 0);
    EXPECT_EQ(CPU_COUNT(&during), 1);
  }
  cpu_set_t after;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(after), &after), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
  // Refusals are reported, not thrown; a negative CPU means "do not pin".
  EXPECT_FALSE(pin_current_thread(CPU_SETSIZE));
  EXPECT_FALSE(pin_current_thread(-1));
  EXPECT_FALSE(ScopedCpuPin(-1).active());
}

TEST(ChunkedVector, AppendsWithoutMovingWhatIsStored) {
  ChunkedVector<Eigen::Matrix<double, 6, 6>> v(100);  // small chunks: many chunk boundaries
  v.push_back(Eigen::Matrix<double, 6, 6>::Identity());
  const auto* first = &v[0];
  for (int k = 1; k < 10'000; ++k) v.push_back(Eigen::Matrix<double, 6, 6>::Constant(k));
  EXPECT_EQ(&v[0], first);  // a std::vector would have reallocated ~14 times
  ASSERT_EQ(v.size(), 10'000u);
  EXPECT_EQ(v[0], (Eigen::Matrix<double, 6, 6>::Identity()));
  EXPECT_EQ(v[9'999](5, 5), 9'999.0);
  EXPECT_EQ(v[4'321](0, 3), 4'321.0);
  const auto copy = v.to_vector();
  ASSERT_EQ(copy.size(), v.size());
  EXPECT_EQ(copy[1'234], v[1'234]);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&v[5'000]) % alignof(Eigen::Matrix<double, 6, 6>), 0u);
  v.clear();
  EXPECT_TRUE(v.empty());
}

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizerShadowMemory = true;  // shadow pages fault on the first real accesses
#else
constexpr bool kSanitizerShadowMemory = false;
#endif

TEST(ChunkedVector, ReservedStorageIsTouchedSoAppendingTakesNoPageFault) {
  if (kSanitizerShadowMemory) GTEST_SKIP() << "sanitizer shadow memory is faulted lazily";
  // 4 MB of 1 kB elements: appended without the reserve, that is ~1000 first touches (page faults
  // of 14-40 µs each on a VM) on the appending thread.
  using Element = std::array<double, 128>;
  constexpr std::size_t kElements = 4096;
  ChunkedVector<Element> v;
  v.reserve(kElements);
  Element e{};
  const ThreadUsage before = ThreadUsage::now();
  for (std::size_t k = 0; k < kElements; ++k) {
    e[0] = static_cast<double>(k);
    v.push_back(e);
  }
  const ThreadUsage faults = ThreadUsage::now() - before;
  EXPECT_LT(faults.minor_faults + faults.major_faults, 20);  // ~1000 without the touch
  EXPECT_EQ(v[kElements - 1][0], static_cast<double>(kElements - 1));
}

TEST(FlightRuntime, PollingWaitTakesSamplesArrivingAtASteadyRate) {
  // No LiDAR (no anchor, no odometry): only the IMU thread's wait is exercised. Samples every
  // 2 ms, poll window ± 0.5 ms: after the period is learnt, samples are taken by polling.
  struct NullSink : OutputSink {
    void on_odometry(const flight::FlightOutput&, int64_t) override {}
  } sink;
  RuntimeParams params;
  params.imu_thread.spin_window_ns = 500'000;
  FlightRuntime rt(pipeline::PipelineParams{}, params, sink);
  rt.start();
  auto next = std::chrono::steady_clock::now();
  constexpr int kSamples = 150;
  for (int k = 0; k < kSamples; ++k) {
    next += std::chrono::milliseconds(2);
    std::this_thread::sleep_until(next);
    core::ImuSample s;
    s.t_ns = (k + 1) * 2'000'000LL;
    s.acc_raw = Eigen::Vector3d(0, 0, 9.81);
    rt.push_imu(s, wall_now_ns());
  }
  rt.stop();
  const RunReport r = rt.report();
  EXPECT_EQ(r.imu_samples, static_cast<uint64_t>(kSamples));
  EXPECT_EQ(r.imu_queue_dropped, 0u);
  EXPECT_GT(r.imu_polled, 0u);  // load can make single samples late; most are polled
  EXPECT_LE(r.imu_polled, static_cast<uint64_t>(kSamples));
}

TEST(CpuKeepAwake, SpinsUnderSchedIdleOnItsCpuUntilDestroyed) {
  const int cpu = last_allowed_cpu();
  std::unique_ptr<CpuKeepAwake> awake = std::make_unique<CpuKeepAwake>(cpu);
  ASSERT_TRUE(awake->active()) << awake->error();  // lowering to SCHED_IDLE needs no privilege
  // SCHED_IDLE runs only when the CPU has nothing else; under a loaded test run that can take a
  // while, so wait up to 5 s for the first spins.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (awake->spins() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_GT(awake->spins(), 0u);
  awake.reset();  // joins: returns only once the spinner stopped
  const CpuKeepAwake bad(CPU_SETSIZE + 5);
  EXPECT_FALSE(bad.active());
  EXPECT_NE(bad.error().find("cannot pin"), std::string::npos) << bad.error();
}

TEST(FlightRuntime, KeepCpuAwakeIsReportedAndNeedsTheImuThreadsCpu) {
  struct NullSink : OutputSink {
    void on_odometry(const flight::FlightOutput&, int64_t) override {}
  } sink;
  RuntimeParams params;
  params.imu_thread.keep_cpu_awake = true;
  params.imu_thread.cpu = last_allowed_cpu();
  {
    FlightRuntime rt(pipeline::PipelineParams{}, params, sink);
    rt.start();
    EXPECT_NE(rt.imu_thread_setup().find("kept awake"), std::string::npos) << rt.imu_thread_setup();
    rt.stop();
    const RunReport r = rt.report();
    EXPECT_TRUE(r.cpu_kept_awake);
    EXPECT_NE(to_json(r).find("\"cpu_kept_awake\": true"), std::string::npos);
  }
  params.imu_thread.cpu = -1;
  FlightRuntime rt(pipeline::PipelineParams{}, params, sink);
  rt.start();
  rt.stop();
  const RunReport r = rt.report();
  EXPECT_FALSE(r.cpu_kept_awake);
  EXPECT_NE(r.notes.find("keep_cpu_awake needs the IMU thread's CPU"), std::string::npos)
      << r.notes;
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

TEST(LatencyHistogram, LogBinsCoverEveryValueWithinOnePart128) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20000; ++i) {
    const int64_t v = static_cast<int64_t>((rng() >> 1) >> (rng() % 63));  // >= 0, all scales
    const int b = LatencyHistogram::bin_of(v);
    ASSERT_GE(b, 0);
    ASSERT_LT(b, LatencyHistogram::kBins);
    ASSERT_LE(LatencyHistogram::bin_low_ns(b), v);
    ASSERT_GE(LatencyHistogram::bin_high_ns(b), v);
    const double width = double(LatencyHistogram::bin_high_ns(b) - LatencyHistogram::bin_low_ns(b));
    ASSERT_LE(width, double(LatencyHistogram::bin_low_ns(b)) / 128.0 + 1e-9);
  }
  EXPECT_EQ(LatencyHistogram::bin_of(-5), 0);
  EXPECT_EQ(LatencyHistogram::bin_of(127), 127);
  EXPECT_EQ(LatencyHistogram::bin_of(128), 128);
  EXPECT_EQ(LatencyHistogram::bin_of(std::numeric_limits<int64_t>::max()),
            LatencyHistogram::kBins - 1);
}

TEST(LatencyHistogram, BeyondTheKeptSamplesPercentilesComeFromBinsWithin08Percent) {
  LatencyHistogram h;
  h.reserve(1000);  // keeps 1000 samples exactly; the other 199 000 only in the bins
  std::mt19937_64 rng(9);
  std::lognormal_distribution<double> lat(std::log(40e3), 0.6);  // ~40 µs, a long tail
  std::vector<int64_t> all;
  for (int i = 0; i < 200000; ++i) {
    const auto v = static_cast<int64_t>(lat(rng));
    all.push_back(v);
    h.record_ns(v);
  }
  const LatencySummary s = h.summary();
  EXPECT_FALSE(s.exact);
  EXPECT_EQ(s.count, 200000u);
  std::vector<int64_t> sorted = all;
  std::sort(sorted.begin(), sorted.end());
  auto exact_us = [&](double q) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * double(sorted.size())));
    return 1e-3 * double(sorted[rank - 1]);
  };
  for (const auto& [got, q] : {std::pair{s.p50_us, 0.5}, {s.p99_us, 0.99}, {s.p999_us, 0.999}}) {
    EXPECT_GE(got, exact_us(q)) << q;
    EXPECT_LE(got, exact_us(q) * (1.0 + 1.0 / 128.0)) << q;
  }
  EXPECT_DOUBLE_EQ(s.max_us, 1e-3 * double(sorted.back()));
  double mean = 0;
  for (int64_t v : all) mean += double(v);
  mean /= double(all.size());
  double var = 0;
  for (int64_t v : all) var += (double(v) - mean) * (double(v) - mean);
  EXPECT_NEAR(s.mean_us, 1e-3 * mean, 1e-6);
  EXPECT_NEAR(s.stddev_us, 1e-3 * std::sqrt(var / double(all.size())), 1e-6);
  // The plot bins still add up to every sample.
  const auto b = h.bins(10.0, 500.0);
  uint64_t total = 0;
  for (uint64_t c : b) total += c;
  EXPECT_EQ(total, 200000u);
  EXPECT_NE(to_string(s).find("(binned)"), std::string::npos);
}

TEST(RunningMoments, MatchesTwoPassMeanAndStddevOnALargeOffsetSignedStream) {
  // A large mean against a small spread, and negative values: where a naive Σx² loses digits.
  RunningMoments m;
  EXPECT_EQ(m.stddev(), 0.0);
  std::vector<double> xs;
  for (int k = 0; k < 10000; ++k) {
    const double x = 5e6 + 3.0 * std::sin(0.37 * k) - (k % 7 == 0 ? 11.0 : 0.0);
    xs.push_back(k % 2 == 0 ? x : -x + 1e7);
  }
  for (double x : xs) m.add(x);
  double mean = 0;
  for (double x : xs) mean += x;
  mean /= static_cast<double>(xs.size());
  double var = 0;
  for (double x : xs) var += (x - mean) * (x - mean);
  var /= static_cast<double>(xs.size());
  EXPECT_EQ(m.count(), xs.size());
  EXPECT_NEAR(m.mean(), mean, 1e-6);
  EXPECT_NEAR(m.stddev(), std::sqrt(var), 1e-9 * std::sqrt(var) + 1e-9);
  RunningMoments signed_only;
  for (double x : {-2.0, -1.0, 0.0, 1.0, 2.0}) signed_only.add(x);
  EXPECT_DOUBLE_EQ(signed_only.mean(), 0.0);
  EXPECT_DOUBLE_EQ(signed_only.stddev(), std::sqrt(2.0));
}

TEST(PathBuilder, ThrottlesToRateAndBoundsLength) {
  PathBuilder path(10.0, 5);
  int appended = 0;
  for (int k = 0; k < 200; ++k) {  // 1 s at 200 Hz
    if (path.offer(
            PathPose{k * 5'000'000LL, Eigen::Vector3d(k, 0, 0), Eigen::Quaterniond::Identity()}))
      ++appended;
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
