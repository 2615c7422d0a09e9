// play_bag: recorded-timing playback.
#include "runtime/bag_player.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace frlio::runtime {

PlayerStats play_bag(pipeline::BagSource& source, FlightRuntime& runtime, double rate,
                     const std::function<void(double)>& progress) {
  if (!(rate > 0)) throw std::invalid_argument("play_bag: rate must be > 0");
  PlayerStats stats;
  pipeline::SourceMessage msg;
  bool first = true;
  int64_t bag_origin_ns = 0;
  const auto wall_origin = std::chrono::steady_clock::now();
  auto last_progress = wall_origin;
  while (source.next(msg)) {
    if (first) {
      bag_origin_ns = msg.log_time_ns;
      first = false;
    }
    const auto due =
        wall_origin + std::chrono::nanoseconds(static_cast<int64_t>(
                          static_cast<double>(msg.log_time_ns - bag_origin_ns) / rate));
    const auto now = std::chrono::steady_clock::now();
    if (due > now) {
      std::this_thread::sleep_until(due);
    } else {
      stats.max_lateness_ms = std::max(
          stats.max_lateness_ms, std::chrono::duration<double, std::milli>(now - due).count());
    }
    if (msg.kind == pipeline::SourceMessage::Kind::kImu) {
      runtime.push_imu(msg.imu);
    } else {
      runtime.push_lidar(std::move(msg.lidar));
    }
    ++stats.messages;
    if (progress && std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(1)) {
      last_progress = std::chrono::steady_clock::now();
      progress(source.progress());
    }
  }
  stats.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_origin).count();
  return stats;
}

}  // namespace frlio::runtime
