// Keeps one CPU from going idle while in scope: a thread pinned to it under SCHED_IDLE (the
// lowest class: it runs only when nothing else on that CPU can) spins with a pause instruction.
// Why: a real-time thread woken on an idle CPU first waits for the CPU to leave its idle state.
// On a VM that CPU is a halted virtual CPU, and the hypervisor may take milliseconds to run it
// again (this VM: sleeping 200 Hz wake-ups up to 27 ms late; with this spinner on the CPU, at most
// 0.75 ms; docs/RESULTS.md session 12). It is `idle=poll` for one CPU, from user space. Cost: that
// CPU never idles (power; on an SMT core the sibling hyperthread shares its pipeline). On
// hardware with a cpuidle driver /dev/cpu_dma_latency is the lighter tool.
#pragma once

#include <atomic>
#include <string>
#include <thread>

namespace frlio::runtime {

class CpuKeepAwake {
 public:
  /// Starts the spinner on `cpu`. If the thread cannot be pinned there or put under SCHED_IDLE it
  /// ends at once (it never spins at a priority that could take time from other work); error()
  /// says why.
  explicit CpuKeepAwake(int cpu);
  ~CpuKeepAwake();
  CpuKeepAwake(const CpuKeepAwake&) = delete;
  CpuKeepAwake& operator=(const CpuKeepAwake&) = delete;

  /// True once the spinner runs pinned under SCHED_IDLE (known when the constructor returns).
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  /// Spin iterations so far (tests: the spinner does run).
  [[nodiscard]] unsigned long long spins() const { return spins_.load(std::memory_order_relaxed); }

 private:
  void run();

  std::atomic<bool> stop_{false};
  std::atomic<unsigned long long> spins_{0};
  bool active_ = false;
  std::string error_;
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace frlio::runtime
