// LatencyHistogram: nearest-rank percentiles over the kept samples, or over the log bins.
#include "runtime/latency_histogram.hpp"

#include <algorithm>
#include <bit>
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

// Lower edge of a log bin (bin ≥ kSubBins) in unsigned arithmetic: one past the last bin is
// 2^63, which int64_t cannot hold.
uint64_t log_bin_low(int bin, int sub_bins) {
  const int e = (bin - sub_bins) / sub_bins;  // bin_of's shift
  const int m = (bin - sub_bins) % sub_bins + sub_bins;
  return uint64_t(m) << e;
}
}  // namespace

LatencyHistogram::LatencyHistogram() : log_bins_(kBins, 0) {}

void LatencyHistogram::reserve(std::size_t n) {
  exact_capacity_ = n;  // beyond it the bins carry on: nothing is allocated on the writer
  samples_ns_.reserve(n);
}

int LatencyHistogram::bin_of(int64_t ns) {
  if (ns < kSubBins) return ns < 0 ? 0 : static_cast<int>(ns);
  const auto v = static_cast<uint64_t>(ns);
  const int e = static_cast<int>(std::bit_width(v)) - 8;  // v >> e in [128, 256)
  return kSubBins + e * kSubBins + static_cast<int>((v >> e) - kSubBins);
}

int64_t LatencyHistogram::bin_low_ns(int bin) {
  return bin < kSubBins ? bin : static_cast<int64_t>(log_bin_low(bin, kSubBins));
}

int64_t LatencyHistogram::bin_high_ns(int bin) {
  // The next bin starts right after this one.
  return bin < kSubBins ? bin : static_cast<int64_t>(log_bin_low(bin + 1, kSubBins) - 1);
}

void LatencyHistogram::record_ns(int64_t ns) {
  if (count_ == 0) shift_ns_ = ns;
  ++count_;
  const double d = static_cast<double>(ns - shift_ns_);
  sum_ns_ += d;
  sum_sq_ns2_ += d * d;
  max_ns_ = count_ == 1 ? ns : std::max(max_ns_, ns);
  ++log_bins_[static_cast<std::size_t>(bin_of(ns))];
  if (samples_ns_.size() < exact_capacity_) samples_ns_.push_back(ns);
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_;
  if (count_ == 0) return s;
  const double n = static_cast<double>(count_);
  const double mean_d = sum_ns_ / n;
  s.mean_us = (static_cast<double>(shift_ns_) + mean_d) * 1e-3;
  s.stddev_us = std::sqrt(std::max(0.0, sum_sq_ns2_ / n - mean_d * mean_d)) * 1e-3;
  s.max_us = static_cast<double>(max_ns_) * 1e-3;
  s.exact = samples_ns_.size() == count_;
  if (s.exact) {
    std::vector<int64_t> sorted = samples_ns_.to_vector();
    std::sort(sorted.begin(), sorted.end());
    s.p50_us = percentile_us(sorted, 0.50);
    s.p99_us = percentile_us(sorted, 0.99);
    s.p999_us = percentile_us(sorted, 0.999);
    return s;
  }
  // Nearest rank over the bins: the upper edge of the bin holding the rank (never above max).
  auto from_bins = [&](double q) {
    const auto rank = std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * n)));
    uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += log_bins_[static_cast<std::size_t>(b)];
      if (seen >= rank) return static_cast<double>(std::min(bin_high_ns(b), max_ns_)) * 1e-3;
    }
    return s.max_us;
  };
  s.p50_us = from_bins(0.50);
  s.p99_us = from_bins(0.99);
  s.p999_us = from_bins(0.999);
  return s;
}

std::vector<uint64_t> LatencyHistogram::bins(double bin_us, double max_us) const {
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(max_us / bin_us)));
  std::vector<uint64_t> counts(n + 1, 0);
  auto slot = [&](double us) {
    return us < 0 ? 0 : std::min(n, static_cast<std::size_t>(us / bin_us));
  };
  if (samples_ns_.size() == count_) {
    for (std::size_t k = 0; k < samples_ns_.size(); ++k) {
      ++counts[slot(static_cast<double>(samples_ns_[k]) * 1e-3)];
    }
    return counts;
  }
  for (int b = 0; b < kBins; ++b) {
    const uint64_t c = log_bins_[static_cast<std::size_t>(b)];
    if (c != 0) counts[slot(static_cast<double>(bin_low_ns(b)) * 1e-3)] += c;
  }
  return counts;
}

std::string to_string(const LatencySummary& s) {
  char buf[220];
  std::snprintf(buf, sizeof(buf),
                "n=%llu mean=%.1fus sd=%.1fus p50=%.1fus p99=%.1fus p99.9=%.1fus max=%.1fus%s",
                static_cast<unsigned long long>(s.count), s.mean_us, s.stddev_us, s.p50_us,
                s.p99_us, s.p999_us, s.max_us, s.exact ? "" : " (binned)");
  return buf;
}

}  // namespace frlio::runtime
