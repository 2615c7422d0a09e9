// Plays a bag into a FlightRuntime at its recorded timing (the paper's replay experiment): a
// player thread sleeps until each message's log time (scaled by 1/rate) and pushes it, as a live
// driver would.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "pipeline/bag_source.hpp"
#include "runtime/flight_runtime.hpp"

namespace frlio::runtime {

struct PlayerStats {
  int64_t messages = 0;
  double wall_s = 0;
  double max_lateness_ms = 0;  ///< how far behind schedule a push happened (player load)
  double late_fraction = 0;    ///< share of messages pushed more than 50 µs after they were due
  bool fifo = false;           ///< ran under SCHED_FIFO
  /// Between consecutive IMU messages, µs: the σ of the intervals the bag schedules (its log
  /// times / rate: the recorded transport jitter) and the σ of (push interval − scheduled
  /// interval), the spread the player's wake-ups add (this machine's timing).
  double imu_schedule_interval_stddev_us = 0;
  double imu_wakeup_added_stddev_us = 0;
  std::string notes;  ///< e.g. "player SCHED_FIFO not permitted"
};

struct PlayerOptions {
  double rate = 1.0;  ///< speed factor (1 = real time), > 0
  /// Each message is slept for until this long before it is due, then polled for (0 = sleep
  /// only; sleep_until alone overshoots by 50-100 µs, more under load).
  int64_t spin_tail_ns = 200'000;
  /// Run the player under SCHED_FIFO (below the IMU thread) while playing, so other load cannot
  /// delay it: it then stands in for a sensor's hardware clock. A refusal is reported in
  /// PlayerStats::notes.
  bool fifo = false;
  /// >= 0: pin the player to this CPU while playing. On the IMU thread's CPU, with the IMU thread
  /// blocking (spin window 0), a push wakes it on the same CPU: no cross-CPU wake-up, which on a
  /// VM means waking an idle virtual CPU (tens to hundreds of µs).
  int cpu = -1;
  std::function<void(double)> progress;  ///< gets the fraction read now and then
};

/// Plays `source` into `runtime` on the calling thread (run it on its own thread for a live-like
/// setup). Timing like a sensor's clock: the bag is read ahead on a helper thread (disk and
/// decoding never delay a push), the thread's timer slack is 1 µs while playing (default 50 µs),
/// plus the options above; the thread's timer slack and scheduling are restored after.
/// `progress` is called on the reader thread.
PlayerStats play_bag(pipeline::BagSource& source, FlightRuntime& runtime,
                     const PlayerOptions& options);

/// The same with default options (sleep then poll the last 200 µs, normal priority).
PlayerStats play_bag(pipeline::BagSource& source, FlightRuntime& runtime, double rate,
                     const std::function<void(double)>& progress = nullptr);

}  // namespace frlio::runtime
