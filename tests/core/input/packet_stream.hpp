// Test helper: synthetic Livox-like packet streams (points evenly spaced in time).
#pragma once

#include <cstdint>

#include "core/sensor_types.hpp"

namespace frlio::core::testing {

/// A packet of `n` points starting at `t0_ns`, spaced `dt_ns` apart; coordinates encode the index.
inline LidarPacket make_packet(int64_t t0_ns, int n, int64_t dt_ns, float tag_x = 0.0f) {
  LidarPacket p;
  p.stamp_ns = t0_ns;
  for (int i = 0; i < n; ++i) {
    LidarPoint q;
    q.t_ns = t0_ns + i * dt_ns;
    q.x_m = 1.0f + tag_x + 0.001f * static_cast<float>(i);
    q.y_m = 2.0f;
    q.z_m = 0.5f;
    p.points.push_back(q);
  }
  return p;
}

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kPacketNs = 10 * kMs;  // 100 Hz packets
constexpr int kPointsPerPacket = 100;    // 100 µs apart
constexpr int64_t kPointDtNs = kPacketNs / kPointsPerPacket;

/// Livox packet k of a stream starting at t0.
inline LidarPacket livox_packet(int64_t t0_ns, int k) {
  return make_packet(t0_ns + k * kPacketNs, kPointsPerPacket, kPointDtNs, static_cast<float>(k));
}

}  // namespace frlio::core::testing
