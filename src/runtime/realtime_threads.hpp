// Placing the real-time threads: CPU pinning and SCHED_FIFO. The IMU thread and whatever feeds it
// (the bag player, the live node's IMU reader) share a CPU, so a push wakes the blocked IMU thread
// where it runs; the feeder's FIFO priority is below the IMU thread's.
#pragma once

#include <pthread.h>
#include <sched.h>

namespace frlio::runtime {

/// The highest-numbered CPU this process may run on (0 on one CPU; a container's cpuset need not
/// start at 0): where the real-time pair (the player or sensor reader, and the IMU thread) goes.
[[nodiscard]] int last_allowed_cpu();

/// Pins `thread` to `cpu`; false if refused (no such CPU, or outside the cpuset).
[[nodiscard]] bool pin_thread(pthread_t thread, int cpu);
/// The same for the calling thread.
[[nodiscard]] inline bool pin_current_thread(int cpu) {
  return pin_thread(pthread_self(), cpu);
}

/// The SCHED_FIFO priority `above_min` over the policy's minimum.
[[nodiscard]] int fifo_priority(int above_min);

/// Runs `thread` under SCHED_FIFO at `priority`: 0, or the error number (EPERM without root or
/// CAP_SYS_NICE).
[[nodiscard]] int set_fifo(pthread_t thread, int priority);

/// Spin-wait hint for busy loops: lets the sibling hyper-thread run and saves power.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

/// Pins the calling thread to `cpu` while in scope (cpu < 0: does nothing), restoring the
/// thread's previous CPU set after.
class ScopedCpuPin {
 public:
  explicit ScopedCpuPin(int cpu);
  ~ScopedCpuPin();
  ScopedCpuPin(const ScopedCpuPin&) = delete;
  ScopedCpuPin& operator=(const ScopedCpuPin&) = delete;
  [[nodiscard]] bool active() const { return active_; }

 private:
  bool active_ = false;
  cpu_set_t previous_{};
};

}  // namespace frlio::runtime
