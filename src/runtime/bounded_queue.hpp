// A bounded multi-producer queue with a drop counter: sources never block on a slow consumer.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace frlio::runtime {

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

  /// Appends; when full the OLDEST element is dropped (fresh sensor data matters more) and counted.
  void push(T value) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (items_.size() >= capacity_) {
        items_.pop_front();
        ++dropped_;
      }
      items_.push_back(std::move(value));
      ++pushed_;
      size_hint_.store(items_.size(), std::memory_order_release);
    }
    cv_.notify_one();
  }

  /// Waits up to `timeout` for an element; nothing when closed and empty, on timeout, or when
  /// woken by wake().
  std::optional<T> pop_for(std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !items_.empty() || closed_ || woken_; });
    woken_ = false;
    return pop_locked();
  }

  /// Ends a waiting pop_for() early (or the next one, if none waits), without an element: lets
  /// another thread give the consumer other work between elements.
  void wake() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      woken_ = true;
    }
    cv_.notify_one();
  }

  /// An element if one is queued, without waiting.
  std::optional<T> try_pop() {
    std::lock_guard<std::mutex> lock(mutex_);
    return pop_locked();
  }

  /// Lock-free hint that an element may be queued (for a consumer polling without the lock).
  [[nodiscard]] bool maybe_has_items() const {
    return size_hint_.load(std::memory_order_acquire) > 0;
  }

  /// Wakes every waiter; pushes after close are still accepted (drained by consumers).
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  [[nodiscard]] bool closed_and_empty() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_ && items_.empty();
  }
  [[nodiscard]] uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }
  [[nodiscard]] uint64_t pushed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pushed_;
  }
  [[nodiscard]] std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.size();
  }

 private:
  std::optional<T> pop_locked() {
    if (items_.empty()) return std::nullopt;
    T value = std::move(items_.front());
    items_.pop_front();
    size_hint_.store(items_.size(), std::memory_order_release);
    return value;
  }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> items_;
  bool closed_ = false;
  bool woken_ = false;
  uint64_t dropped_ = 0;
  uint64_t pushed_ = 0;
  std::atomic<std::size_t> size_hint_{0};
};

}  // namespace frlio::runtime
