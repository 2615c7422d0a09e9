// Latency / interval statistics for run reports: exact percentiles over recorded samples.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/chunked_vector.hpp"

namespace frlio::runtime {

struct LatencySummary {
  uint64_t count = 0;
  double mean_us = 0, stddev_us = 0, p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
};

/// Records durations in ns (single writer; chunked, so recording never reallocates on the IMU
/// thread however long the run); summary() sorts a copy. Memory: 8 bytes a sample, so a 10-minute
/// 200 Hz run holds 120 000 samples (~1 MB).
class LatencyHistogram {
 public:
  /// Pre-allocates and touches room for n samples (call before the real-time thread starts).
  void reserve(std::size_t n) { samples_ns_.reserve(n); }
  void record_ns(int64_t ns) { samples_ns_.push_back(ns); }
  [[nodiscard]] LatencySummary summary() const;
  [[nodiscard]] std::size_t count() const { return samples_ns_.size(); }
  /// Counts per bin of `bin_us` width up to `max_us` (the last bin collects the rest).
  [[nodiscard]] std::vector<uint64_t> bins(double bin_us, double max_us) const;

 private:
  ChunkedVector<int64_t> samples_ns_;
};

/// One-line human summary, e.g. "n=12000 p50=12.3us p99=40.1us p99.9=80.0us max=120.0us".
[[nodiscard]] std::string to_string(const LatencySummary& s);

}  // namespace frlio::runtime
