// When each IMU sample arrived from DDS, so the output side can measure "IMU sample received →
// /odom written" without the runtime's API carrying a wall time. One writer (the IMU reader
// thread), one reader (the runtime's IMU thread); a short lock, bounded memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace frlio::node {

class ArrivalLog {
 public:
  explicit ArrivalLog(std::size_t capacity = 4096) : capacity_(capacity) {}

  /// Records that the sample stamped `t_ns` arrived at monotonic wall time `arrival_ns`.
  void record(int64_t t_ns, int64_t arrival_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.push_back({t_ns, arrival_ns});
    if (entries_.size() > capacity_) entries_.pop_front();  // e.g. outputs stopped (scan_rate)
  }

  /// Arrival time of the sample stamped `t_ns`; entries older than it are discarded (outputs come
  /// in stamp order; samples the runtime dropped never get an output). nullopt if not recorded.
  std::optional<int64_t> take(int64_t t_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!entries_.empty() && entries_.front().t_ns < t_ns) entries_.pop_front();
    if (entries_.empty() || entries_.front().t_ns != t_ns) return std::nullopt;
    const int64_t arrival = entries_.front().arrival_ns;
    entries_.pop_front();
    return arrival;
  }

 private:
  struct Entry {
    int64_t t_ns;
    int64_t arrival_ns;
  };
  std::size_t capacity_;
  std::mutex mutex_;
  std::deque<Entry> entries_;
};

}  // namespace frlio::node
