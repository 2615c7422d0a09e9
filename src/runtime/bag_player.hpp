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
};

/// Plays `source` into `runtime` on the calling thread (run it on its own thread for a live-like
/// setup). rate > 0: speed factor (1 = real time). `progress` gets the fraction read now and then.
PlayerStats play_bag(pipeline::BagSource& source, FlightRuntime& runtime, double rate,
                     const std::function<void(double)>& progress = nullptr);

}  // namespace frlio::runtime
