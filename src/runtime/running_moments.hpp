// Mean and standard deviation of a stream of signed values in O(1) memory (Welford's update, so
// the variance stays accurate when the mean is large against the spread). For values that may be
// negative, which LatencyHistogram (durations) does not take.
#pragma once

#include <cmath>
#include <cstdint>

namespace frlio::runtime {

class RunningMoments {
 public:
  void add(double x) {
    ++count_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(count_);
    m2_ += delta * (x - mean_);
  }
  [[nodiscard]] uint64_t count() const { return count_; }
  [[nodiscard]] double mean() const { return mean_; }
  /// Population standard deviation (divides by n); 0 for fewer than two values.
  [[nodiscard]] double stddev() const {
    return count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_)) : 0.0;
  }

 private:
  uint64_t count_ = 0;
  double mean_ = 0, m2_ = 0;
};

}  // namespace frlio::runtime
