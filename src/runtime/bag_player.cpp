// play_bag: recorded-timing playback.
#include "runtime/bag_player.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "runtime/realtime_threads.hpp"
#include "runtime/running_moments.hpp"
#include "runtime/runtime_params.hpp"

namespace frlio::runtime {

namespace {
// Restores the calling thread's timer slack on scope exit.
class TimerSlack {
 public:
  explicit TimerSlack(unsigned long slack_ns) : previous_(prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0)) {
    prctl(PR_SET_TIMERSLACK, slack_ns, 0, 0, 0);
  }
  ~TimerSlack() {
    if (previous_ > 0) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(previous_), 0, 0, 0);
  }
  TimerSlack(const TimerSlack&) = delete;
  TimerSlack& operator=(const TimerSlack&) = delete;

 private:
  int previous_;
};

// SCHED_FIFO for the calling thread while in scope (if asked and permitted), restored after.
class FifoScope {
 public:
  explicit FifoScope(bool wanted) {
    if (!wanted) return;
    pthread_getschedparam(pthread_self(), &old_policy_, &old_param_);
    const int rc = set_fifo(pthread_self(), fifo_priority(kImuSourceFifoAboveMin));
    active_ = rc == 0;
    if (!active_) error_ = std::strerror(rc);
  }
  ~FifoScope() {
    if (active_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  }
  FifoScope(const FifoScope&) = delete;
  FifoScope& operator=(const FifoScope&) = delete;
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  bool active_ = false;
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  std::string error_;
};
}  // namespace

PlayerStats play_bag(pipeline::BagSource& source, FlightRuntime& runtime, double rate,
                     const std::function<void(double)>& progress) {
  PlayerOptions options;
  options.rate = rate;
  options.progress = progress;
  return play_bag(source, runtime, options);
}

namespace {
// Reads the bag on its own thread (disk, decoding, allocation) so the timing thread only sleeps and
// pushes: a slow read can no longer make a message late.
class ReadAhead {
 public:
  ReadAhead(pipeline::BagSource& source, const std::function<void(double)>& progress)
      : source_(source), progress_(progress), thread_([this] { run(); }) {}
  ~ReadAhead() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;

  /// The next message; false at the end. Rethrows a reader error.
  bool next(pipeline::SourceMessage& out) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return !queue_.empty() || done_; });
    if (queue_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return false;
    }
    out = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return true;
  }

 private:
  static constexpr std::size_t kCapacity = 512;  // ~1.7 s of a Mid-360 bag (IMU + packets)

  void run() {
    try {
      pipeline::SourceMessage msg;
      auto last_progress = std::chrono::steady_clock::now();
      while (source_.next(msg)) {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return queue_.size() < kCapacity || stop_; });
        if (stop_) break;
        queue_.push_back(std::move(msg));
        lock.unlock();
        cv_.notify_all();
        if (progress_ &&
            std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(1)) {
          last_progress = std::chrono::steady_clock::now();
          progress_(source_.progress());
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
  }

  pipeline::BagSource& source_;
  std::function<void(double)> progress_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<pipeline::SourceMessage> queue_;
  bool done_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts after the members it uses exist
};
}  // namespace

PlayerStats play_bag(pipeline::BagSource& source, FlightRuntime& runtime,
                     const PlayerOptions& options) {
  const double rate = options.rate;
  if (!(rate > 0)) throw std::invalid_argument("play_bag: rate must be > 0");
  // The reader thread starts first, so it inherits neither SCHED_FIFO nor the pinning below: it
  // decodes for ms at a time, and at the player's priority on the player's CPU it would hold the
  // player (and the IMU thread's CPU) off until it blocks.
  ReadAhead reader(source, options.progress);
  const TimerSlack slack(1'000);
  const FifoScope fifo(options.fifo);
  const ScopedCpuPin pin(options.cpu);
  const auto spin_tail = std::chrono::nanoseconds(std::max<int64_t>(0, options.spin_tail_ns));
  int64_t late = 0;
  RunningMoments schedule_us, wakeup_added_us;  // IMU messages, see PlayerStats
  int64_t previous_imu_due_ns = 0, previous_imu_pushed_ns = 0;
  PlayerStats stats;
  stats.fifo = fifo.active();
  if (options.fifo && !fifo.active())
    stats.notes = "player SCHED_FIFO not permitted (" + fifo.error() + ")";
  if (options.cpu >= 0 && !pin.active())
    stats.notes += std::string(stats.notes.empty() ? "" : "; ") + "player CPU pinning refused";
  pipeline::SourceMessage msg;
  bool first = true;
  int64_t bag_origin_ns = 0;
  auto wall_origin = std::chrono::steady_clock::now();
  while (reader.next(msg)) {
    if (first) {
      bag_origin_ns = msg.log_time_ns;
      wall_origin = std::chrono::steady_clock::now();
      first = false;
    }
    const auto due =
        wall_origin + std::chrono::nanoseconds(static_cast<int64_t>(
                          static_cast<double>(msg.log_time_ns - bag_origin_ns) / rate));
    auto now = std::chrono::steady_clock::now();
    if (due - spin_tail > now) std::this_thread::sleep_until(due - spin_tail);
    while ((now = std::chrono::steady_clock::now()) < due) {
    }
    const double lateness_ms = std::chrono::duration<double, std::milli>(now - due).count();
    stats.max_lateness_ms = std::max(stats.max_lateness_ms, lateness_ms);
    if (lateness_ms > 0.05) ++late;
    if (msg.kind == pipeline::SourceMessage::Kind::kImu) {
      const int64_t pushed_ns = wall_now_ns();
      runtime.push_imu(msg.imu, pushed_ns);  // handed over now: the latency starts here
      const int64_t due_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch()).count();
      if (previous_imu_due_ns != 0) {
        const int64_t scheduled_ns = due_ns - previous_imu_due_ns;
        schedule_us.add(1e-3 * static_cast<double>(scheduled_ns));
        wakeup_added_us.add(
            1e-3 * static_cast<double>((pushed_ns - previous_imu_pushed_ns) - scheduled_ns));
      }
      previous_imu_due_ns = due_ns;
      previous_imu_pushed_ns = pushed_ns;
    } else {
      runtime.push_lidar(std::move(msg.lidar));
    }
    ++stats.messages;
  }
  stats.imu_schedule_interval_stddev_us = schedule_us.stddev();
  stats.imu_wakeup_added_stddev_us = wakeup_added_us.stddev();
  stats.late_fraction = stats.messages > 0 ? static_cast<double>(late) / stats.messages : 0.0;
  stats.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_origin).count();
  return stats;
}

}  // namespace frlio::runtime
