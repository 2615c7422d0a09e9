// Fault injection for simulated flights: LiDAR dropouts, IMU gaps, a LiDAR clock offset, and
// duplicated or reordered messages.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/random.hpp"

namespace frlio::sim {

/// [start_s, start_s + length_s), seconds after the flight start.
struct TimeWindow {
  double start_s = 0.0;
  double length_s = 0.0;
  [[nodiscard]] bool contains(double t_s) const {
    return t_s >= start_s && t_s < start_s + length_s;
  }
};

/// Parses "START:LEN" (seconds). Throws std::invalid_argument with the offending text.
TimeWindow parse_time_window(const std::string& text);

struct FaultConfig {
  std::vector<TimeWindow> lidar_dropouts;  ///< LiDAR messages stamped inside are removed
  std::vector<TimeWindow> imu_gaps;        ///< IMU samples stamped inside are removed
  double lidar_clock_offset_s = 0.0;       ///< LiDAR stamps = true capture time + offset
  double duplicate_probability = 0.0;      ///< per LiDAR/IMU message: sent twice
  double reorder_probability = 0.0;        ///< per LiDAR/IMU message: swapped with the next one
  void validate() const;
  [[nodiscard]] bool any() const;
};

/// A message with the time the recorder received it (bag log time).
template <class T>
struct Received {
  T msg;
  int64_t receive_ns = 0;
};

/// Duplicates and reorders one topic's messages (drop windows are applied by the caller).
/// Receive times stay increasing: a reordered pair arrives swapped, 1 µs apart.
template <class T>
class FaultStream {
 public:
  FaultStream(double duplicate_probability, double reorder_probability, uint64_t seed,
              const std::string& topic)
      : dup_p_(duplicate_probability),
        reorder_p_(reorder_probability),
        rng_(seed, "faults." + topic) {}

  void push(T msg, int64_t receive_ns, std::vector<Received<T>>& out) {
    if (held_) {
      emit(std::move(msg), receive_ns, out);
      emit(std::move(held_->msg), receive_ns + 1000, out);
      held_.reset();
      return;
    }
    if (reorder_p_ > 0 && rng_.uniform() < reorder_p_) {
      held_ = Received<T>{std::move(msg), receive_ns};
      return;
    }
    emit(std::move(msg), receive_ns, out);
  }
  /// Releases a message still held for reordering.
  void flush(std::vector<Received<T>>& out) {
    if (held_) emit(std::move(held_->msg), held_->receive_ns, out);
    held_.reset();
  }

 private:
  void emit(T msg, int64_t receive_ns, std::vector<Received<T>>& out) {
    const bool dup = dup_p_ > 0 && rng_.uniform() < dup_p_;
    if (dup) out.push_back({msg, receive_ns});
    out.push_back({std::move(msg), dup ? receive_ns + 500 : receive_ns});
  }

  double dup_p_, reorder_p_;
  RandomStream rng_;
  std::optional<Received<T>> held_;
};

}  // namespace frlio::sim
