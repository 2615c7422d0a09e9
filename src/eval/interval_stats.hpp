// Message-interval statistics (the paper's Fig. 3): mean, σ, p50, p99, max, and a histogram.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace frlio::eval {

/// Intervals Δ_k = t_{k+1} − t_k of stamps in arrival order (ms).
struct IntervalStats {
  size_t count = 0;  ///< number of intervals (stamps − 1)
  double mean_ms = 0, std_ms = 0, p50_ms = 0, p99_ms = 0, min_ms = 0, max_ms = 0;
  double rate_hz = 0;         ///< 1000 / mean_ms
  size_t non_increasing = 0;  ///< intervals ≤ 0 (repeated or backward stamps)
  std::vector<double> intervals_ms;
};

/// σ is the population standard deviation; percentiles use linear interpolation (numpy default).
IntervalStats compute_interval_stats(std::span<const int64_t> stamps_ns);

struct Histogram {
  double bin_width = 0;
  double first_edge = 0;       ///< left edge of bin 0
  std::vector<size_t> counts;  ///< counts[b] for [first_edge + b·w, first_edge + (b+1)·w)
};

/// Fixed-width histogram over [lo, hi): values outside are clamped into the end bins. At most
/// 100000 bins (throws std::invalid_argument beyond, or when bin_width ≤ 0 or hi ≤ lo).
Histogram make_histogram(std::span<const double> values, double lo, double hi, double bin_width);

}  // namespace frlio::eval
