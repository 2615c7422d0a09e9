// Ctrl-C / SIGTERM as a polled flag, without a global: SIGINT and SIGTERM are blocked in this
// thread (and every thread created later, e.g. Cyclone's) and one watcher thread takes them with
// sigtimedwait. Create it before any other thread. A second signal ends the process at once, for
// a shutdown that hangs.
#pragma once

#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <ctime>
#include <thread>

namespace frlio::apps {

class StopSignal {
 public:
  StopSignal() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &previous_);
    watcher_ = std::thread([this] { watch(); });
  }
  ~StopSignal() {
    done_.store(true);
    watcher_.join();
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  [[nodiscard]] bool requested() const { return requested_.load(); }
  /// The signal that asked to stop (0 if none).
  [[nodiscard]] int signal_number() const { return signal_.load(); }

 private:
  void watch() {
    const timespec poll{0, 100'000'000};  // 100 ms: bounds how long the destructor waits
    while (!done_.load()) {
      const int sig = sigtimedwait(&set_, nullptr, &poll);
      if (sig <= 0) continue;
      if (requested_.exchange(true)) std::_Exit(128 + sig);  // second signal: give up now
      signal_.store(sig);
    }
  }

  sigset_t set_{};
  sigset_t previous_{};
  std::atomic<bool> requested_{false};
  std::atomic<bool> done_{false};
  std::atomic<int> signal_{0};
  std::thread watcher_;
};

}  // namespace frlio::apps
