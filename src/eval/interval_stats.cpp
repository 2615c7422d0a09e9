// Message-interval statistics (see interval_stats.hpp).
#include "eval/interval_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "eval/statistics.hpp"

namespace frlio::eval {

IntervalStats compute_interval_stats(std::span<const int64_t> stamps_ns) {
  IntervalStats out;
  if (stamps_ns.size() < 2) return out;
  out.intervals_ms.reserve(stamps_ns.size() - 1);
  for (size_t k = 1; k < stamps_ns.size(); ++k) {
    const int64_t d = stamps_ns[k] - stamps_ns[k - 1];
    if (d <= 0) ++out.non_increasing;
    out.intervals_ms.push_back(static_cast<double>(d) * 1e-6);
  }
  // Signed intervals: compute_stats's mean/std/min/max are plain moments of the values.
  const ErrorStats s = compute_stats(out.intervals_ms);
  out.count = s.count;
  out.mean_ms = s.mean;
  out.std_ms = s.std;
  out.min_ms = s.min;
  out.max_ms = s.max;
  out.p50_ms = s.median;
  out.p99_ms = percentile(out.intervals_ms, 99.0);
  out.rate_hz = out.mean_ms > 0 ? 1000.0 / out.mean_ms : 0.0;
  return out;
}

Histogram make_histogram(std::span<const double> values, double lo, double hi, double bin_width) {
  if (!(bin_width > 0) || !(hi > lo))
    throw std::invalid_argument("make_histogram: bad range or width");
  const double bins = std::ceil((hi - lo) / bin_width);
  if (bins > 100000) throw std::invalid_argument("make_histogram: more than 100000 bins");
  Histogram h;
  h.bin_width = bin_width;
  h.first_edge = lo;
  h.counts.assign(static_cast<size_t>(std::max(1.0, bins)), 0);
  for (double v : values) {
    if (std::isnan(v)) continue;
    const double b = std::floor((v - lo) / bin_width);
    const size_t index = b < 0 ? 0 : std::min(static_cast<size_t>(b), h.counts.size() - 1);
    ++h.counts[index];
  }
  return h;
}

}  // namespace frlio::eval
