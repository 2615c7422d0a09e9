// Summary statistics (see statistics.hpp).
#include "eval/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace frlio::eval {
namespace {

std::vector<double> finite_sorted(std::span<const double> values) {
  std::vector<double> out;
  out.reserve(values.size());
  for (double v : values) {
    if (!std::isnan(v)) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double sorted_percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double rank = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = rank - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

}  // namespace

ErrorStats compute_stats(std::span<const double> values) {
  const std::vector<double> sorted = finite_sorted(values);
  ErrorStats stats;
  stats.count = sorted.size();
  if (sorted.empty()) return stats;
  double sum = 0, sum_sq = 0;
  for (double v : sorted) {
    sum += v;
    sum_sq += v * v;
  }
  const double n = static_cast<double>(sorted.size());
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_sq / n);
  double var = 0;
  for (double v : sorted) var += (v - stats.mean) * (v - stats.mean);
  stats.std = std::sqrt(var / n);
  stats.median = sorted_percentile(sorted, 50.0);
  stats.min = sorted.front();
  stats.max = sorted.back();
  return stats;
}

double percentile(std::span<const double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile: p must be in [0, 100]");
  return sorted_percentile(finite_sorted(values), p);
}

double population_std(std::span<const double> values) {
  return compute_stats(values).std;
}

}  // namespace frlio::eval
