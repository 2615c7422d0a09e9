// Hands the newest IESKF-corrected state from the mapping thread to the IMU thread. The IMU thread
// polls a version counter without locking; the lock is taken only to copy a new anchor (a few
// hundred bytes: the critical section is well under a microsecond).
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>

#include "core/imu_model.hpp"
#include "core/nav_state.hpp"

namespace frlio::runtime {

struct AnchorMessage {
  core::NavState state;
  core::StateMatrix covariance = core::StateMatrix::Zero();
  core::AccelNormaliser normaliser;
  int64_t ready_wall_ns = 0;  ///< when the mapping thread published it (latency accounting)
  bool degraded = false;      ///< the scan's registration was degenerate (ScanStatus::kDegraded)
};

class AnchorExchange {
 public:
  void publish(const AnchorMessage& anchor) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      slot_ = anchor;
    }
    version_.fetch_add(1, std::memory_order_release);
  }

  /// The newest anchor if it changed since `seen_version` (which is then updated).
  std::optional<AnchorMessage> take_if_newer(uint64_t& seen_version) {
    const uint64_t v = version_.load(std::memory_order_acquire);
    if (v == seen_version) return std::nullopt;
    std::lock_guard<std::mutex> lock(mutex_);
    seen_version = version_.load(std::memory_order_relaxed);
    return slot_;
  }

 private:
  std::mutex mutex_;
  AnchorMessage slot_;
  std::atomic<uint64_t> version_{0};
};

}  // namespace frlio::runtime
