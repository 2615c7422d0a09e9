#include "runtime/realtime_threads.hpp"

namespace frlio::runtime {

int last_allowed_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 0;
  for (int cpu = CPU_SETSIZE - 1; cpu > 0; --cpu) {
    if (CPU_ISSET(cpu, &set)) return cpu;
  }
  return 0;
}

bool pin_thread(pthread_t thread, int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(thread, sizeof(set), &set) == 0;
}

int fifo_priority(int above_min) {
  return sched_get_priority_min(SCHED_FIFO) + above_min;
}

int set_fifo(pthread_t thread, int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(thread, SCHED_FIFO, &sp);
}

ScopedCpuPin::ScopedCpuPin(int cpu) {
  if (cpu < 0) return;
  if (pthread_getaffinity_np(pthread_self(), sizeof(previous_), &previous_) != 0) return;
  active_ = pin_current_thread(cpu);
}

ScopedCpuPin::~ScopedCpuPin() {
  if (!active_) return;
  pthread_setaffinity_np(pthread_self(), sizeof(previous_), &previous_);
}

}  // namespace frlio::runtime
