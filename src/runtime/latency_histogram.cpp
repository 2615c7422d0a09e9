// LatencyHistogram: nearest-rank percentiles over the recorded samples.
#include "runtime/latency_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace frlio::runtime {

namespace {
double percentile_us(const std::vector<int64_t>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  const std::size_t idx = std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1);
  return static_cast<double>(sorted[idx]) * 1e-3;
}
}  // namespace

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = samples_ns_.size();
  if (samples_ns_.empty()) return s;
  std::vector<int64_t> sorted = samples_ns_.to_vector();
  std::sort(sorted.begin(), sorted.end());
  double sum = 0, sum_sq = 0;
  for (int64_t v : sorted) {
    sum += static_cast<double>(v);
  }
  const double mean = sum / static_cast<double>(sorted.size());
  for (int64_t v : sorted)
    sum_sq += (static_cast<double>(v) - mean) * (static_cast<double>(v) - mean);
  s.mean_us = mean * 1e-3;
  s.stddev_us = std::sqrt(sum_sq / static_cast<double>(sorted.size())) * 1e-3;
  s.p50_us = percentile_us(sorted, 0.50);
  s.p99_us = percentile_us(sorted, 0.99);
  s.p999_us = percentile_us(sorted, 0.999);
  s.max_us = static_cast<double>(sorted.back()) * 1e-3;
  return s;
}

std::vector<uint64_t> LatencyHistogram::bins(double bin_us, double max_us) const {
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(max_us / bin_us)));
  std::vector<uint64_t> counts(n + 1, 0);
  for (std::size_t k = 0; k < samples_ns_.size(); ++k) {
    const double us = static_cast<double>(samples_ns_[k]) * 1e-3;
    const auto b = us < 0 ? 0 : std::min(n, static_cast<std::size_t>(us / bin_us));
    ++counts[b];
  }
  return counts;
}

std::string to_string(const LatencySummary& s) {
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "n=%llu mean=%.1fus sd=%.1fus p50=%.1fus p99=%.1fus p99.9=%.1fus max=%.1fus",
                static_cast<unsigned long long>(s.count), s.mean_us, s.stddev_us, s.p50_us,
                s.p99_us, s.p999_us, s.max_us);
  return buf;
}

}  // namespace frlio::runtime
