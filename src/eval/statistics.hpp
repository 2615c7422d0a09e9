// Summary statistics (RMSE, mean, median, σ, percentiles) used by every metric.
#pragma once

#include <span>

#include "eval/types.hpp"

namespace frlio::eval {

/// count, RMSE = sqrt(mean(e²)), mean, median, population σ (as numpy/evo: divide by n), min, max.
/// NaN entries are skipped. All zeros when no finite values.
ErrorStats compute_stats(std::span<const double> values);

/// Percentile p in [0, 100] with linear interpolation between order statistics (numpy's default
/// "linear" method: rank = p/100·(n−1)). NaN when empty. Throws std::invalid_argument for p
/// outside [0, 100].
double percentile(std::span<const double> values, double p);

/// Population standard deviation; NaN entries skipped; 0 for fewer than one value.
double population_std(std::span<const double> values);

}  // namespace frlio::eval
