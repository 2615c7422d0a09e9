#include "runtime/cpu_keep_awake.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <future>

#include "runtime/realtime_threads.hpp"

namespace frlio::runtime {

CpuKeepAwake::CpuKeepAwake(int cpu) {
  std::promise<void> placed;
  std::future<void> placed_done = placed.get_future();
  thread_ = std::thread([this, cpu, &placed] {
    // SCHED_IDLE first, so the thread never spins above the idle class, then the CPU.
    sched_param sp{};
    const int rc = pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp);
    if (rc != 0) {
      error_ = std::string("SCHED_IDLE refused (") + std::strerror(rc) + ")";
    } else if (!pin_current_thread(cpu)) {
      error_ = "cannot pin to CPU " + std::to_string(cpu);
    } else {
      active_ = true;
    }
    const bool spin = active_;
    placed.set_value();
    if (spin) run();
  });
  placed_done.wait();
}

CpuKeepAwake::~CpuKeepAwake() {
  stop_.store(true, std::memory_order_relaxed);
  thread_.join();
}

void CpuKeepAwake::run() {
  while (!stop_.load(std::memory_order_relaxed)) {
    for (int k = 0; k < 64; ++k) cpu_relax();
    spins_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace frlio::runtime
