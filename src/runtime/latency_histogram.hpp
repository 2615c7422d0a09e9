// Latency / interval statistics for run reports: exact percentiles while the run fits the
// recorded samples, log-binned ones (≤ 0.8 % high) after that, in memory that never grows.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/chunked_vector.hpp"

namespace frlio::runtime {

struct LatencySummary {
  uint64_t count = 0;
  double mean_us = 0, stddev_us = 0, p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
  /// false: more samples than were kept, so the percentiles come from the log bins (each the
  /// upper edge of its 1/128-octave bin: at most 0.8 % above the exact value); mean, stddev and
  /// max stay exact.
  bool exact = true;
};

/// Records durations in ns from one writer, allocation-free on the recording thread once
/// reserved. The first `exact_capacity` samples are kept (8 B each) for exact nearest-rank
/// percentiles; every sample also lands in fixed log-linear bins (7 296 × 8 B = 57 KiB), so a
/// live run of any length keeps flat memory and still reports p50/p99/p99.9.
class LatencyHistogram {
 public:
  /// Exact samples kept by default: 5.5 minutes at 200 Hz (512 KiB).
  static constexpr std::size_t kDefaultExactCapacity = std::size_t{1} << 16;

  LatencyHistogram();
  /// Pre-allocates and touches room for n exact samples (call before the real-time thread
  /// starts) and makes n the exact capacity.
  void reserve(std::size_t n);
  void record_ns(int64_t ns);
  [[nodiscard]] LatencySummary summary() const;
  [[nodiscard]] std::size_t count() const { return static_cast<std::size_t>(count_); }
  /// Counts per bin of `bin_us` width up to `max_us` (the last bin collects the rest); from the
  /// log bins (each counted at its lower edge) once the exact samples are exhausted.
  [[nodiscard]] std::vector<uint64_t> bins(double bin_us, double max_us) const;

  /// The log-linear bin of a value and that bin's inclusive ns range (exposed for tests).
  static constexpr int kSubBins = 128;  // per octave above 128 ns; exact below
  static constexpr int kBins = kSubBins + 56 * kSubBins;
  [[nodiscard]] static int bin_of(int64_t ns);
  [[nodiscard]] static int64_t bin_low_ns(int bin);
  [[nodiscard]] static int64_t bin_high_ns(int bin);

 private:
  ChunkedVector<int64_t> samples_ns_;
  std::size_t exact_capacity_ = kDefaultExactCapacity;
  std::vector<uint64_t> log_bins_;  // kBins counts, allocated once in the constructor
  uint64_t count_ = 0;
  double sum_ns_ = 0, sum_sq_ns2_ = 0;  // about shift_ns_ (numerically safe variance)
  int64_t shift_ns_ = 0;
  int64_t max_ns_ = 0;
};

/// One-line human summary, e.g. "n=12000 p50=12.3us p99=40.1us p99.9=80.0us max=120.0us".
[[nodiscard]] std::string to_string(const LatencySummary& s);

}  // namespace frlio::runtime
