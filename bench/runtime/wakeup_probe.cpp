// How late this machine wakes a thread placed like the bag player (the sensor's stand-in in the
// real-time replay): pinned to the last CPU, SCHED_FIFO, timer slack 1 µs, sleeping until 200 µs
// before each due time and spinning to it, on a 5 ms (200 Hz) schedule, with nothing else to do.
// Whatever lateness it sees is the machine's (kernel, hypervisor), not fr-lio's, and it bounds
// from below the wall-interval σ a consumer of these wake-ups can reach.
//
// With --keep-cpu-awake a runtime::CpuKeepAwake spinner (SCHED_IDLE) keeps that CPU from idling,
// as `frlio replay --realtime --keep-cpu-awake` does for the IMU thread's CPU: the lateness that
// remains is not the CPU's exit from idle (on a VM: the halted virtual CPU being run again).
//
// Usage: frlio_wakeup_probe [SECONDS (60)] [PERIOD_US (5000)] [SPIN_US (200)] [--keep-cpu-awake]
#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "runtime/cpu_keep_awake.hpp"
#include "runtime/realtime_threads.hpp"

namespace {

double arg(int argc, char** argv, int i, double fallback) {
  if (argc <= i) return fallback;
  char* end = nullptr;
  const double v = std::strtod(argv[i], &end);
  if (end == argv[i] || !std::isfinite(v) || v <= 0) {
    std::fprintf(stderr, "frlio_wakeup_probe: argument %d must be a positive number, got '%s'\n", i,
                 argv[i]);
    std::exit(2);
  }
  return v;
}

double quantile(const std::vector<double>& sorted, double q) {
  return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h")) {
    std::puts(
        "Usage: frlio_wakeup_probe [SECONDS (60)] [PERIOD_US (5000)] [SPIN_US (200)] "
        "[--keep-cpu-awake]");
    return 0;
  }
  bool keep_awake = false;
  if (argc > 1 && std::string_view(argv[argc - 1]) == "--keep-cpu-awake") {
    keep_awake = true;
    --argc;
  }
  const double seconds = arg(argc, argv, 1, 60);
  const auto period_us = static_cast<long long>(arg(argc, argv, 2, 5000));
  const auto spin_us = static_cast<long long>(arg(argc, argv, 3, 200));
  const int cpu = frlio::runtime::last_allowed_cpu();
  const bool pinned = frlio::runtime::pin_current_thread(cpu);
  const int fifo_rc = frlio::runtime::set_fifo(pthread_self(), frlio::runtime::fifo_priority(10));
  prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);
  std::unique_ptr<frlio::runtime::CpuKeepAwake> awake;
  if (keep_awake) awake = std::make_unique<frlio::runtime::CpuKeepAwake>(cpu);
  std::printf(
      "CPU %d %s, SCHED_FIFO %s, period %lld us, spin %lld us, %.0f s, CPU kept awake: %s\n", cpu,
      pinned ? "pinned" : "not pinned", fifo_rc == 0 ? "on" : "refused", period_us, spin_us,
      seconds,
      !awake            ? "no"
      : awake->active() ? "yes"
                        : ("refused, " + awake->error()).c_str());

  using Clock = std::chrono::steady_clock;
  const auto n = static_cast<long long>(seconds * 1e6 / static_cast<double>(period_us));
  std::vector<double> late_ms, interval_ms;
  late_ms.reserve(static_cast<std::size_t>(n));
  interval_ms.reserve(static_cast<std::size_t>(n));
  const auto origin = Clock::now();
  auto previous = origin;
  for (long long k = 1; k <= n; ++k) {
    const auto due = origin + std::chrono::microseconds(period_us * k);
    std::this_thread::sleep_until(due - std::chrono::microseconds(spin_us));
    auto now = Clock::now();
    while ((now = Clock::now()) < due) {
    }
    late_ms.push_back(std::chrono::duration<double, std::milli>(now - due).count());
    if (k > 1)
      interval_ms.push_back(std::chrono::duration<double, std::milli>(now - previous).count());
    previous = now;
  }
  if (late_ms.empty() || interval_ms.empty()) {
    std::puts("too short: no wake-ups measured");
    return 1;
  }
  std::vector<double> sorted = late_ms;
  std::sort(sorted.begin(), sorted.end());
  const auto count_over = [&](double ms) {
    return std::count_if(late_ms.begin(), late_ms.end(), [ms](double x) { return x > ms; });
  };
  double mean = 0, var = 0;
  for (double x : interval_ms) mean += x;
  mean /= static_cast<double>(interval_ms.size());
  for (double x : interval_ms) var += (x - mean) * (x - mean);
  var /= static_cast<double>(interval_ms.size());
  std::printf(
      "lateness ms: p50 %.3f  p99 %.3f  p99.9 %.3f  max %.2f;  > 1 ms %ld, > 5 ms %ld, "
      "> 10 ms %ld of %zu\n",
      quantile(sorted, 0.5), quantile(sorted, 0.99), quantile(sorted, 0.999), sorted.back(),
      static_cast<long>(count_over(1)), static_cast<long>(count_over(5)),
      static_cast<long>(count_over(10)), sorted.size());
  std::printf("wake-up interval: mean %.4f ms, σ %.3f ms\n", mean, std::sqrt(var));
  return 0;
}
