// px4_msgs/msg/VehicleOdometry (PX4 v1.14 .. main, MESSAGE_VERSION 0) as a plain struct.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <limits>

namespace frlio::io::msg {

/// px4_msgs/msg/VehicleOdometry. PX4 frames: NED/FRD world, FRD body; NaN marks invalid values.
/// CDR payload is 114 bytes (interop.md §5).
struct VehicleOdometry {
  static constexpr uint32_t kMessageVersion = 0;
  static constexpr uint8_t kPoseFrameUnknown = 0;
  static constexpr uint8_t kPoseFrameNed = 1;
  static constexpr uint8_t kPoseFrameFrd = 2;
  static constexpr uint8_t kVelocityFrameUnknown = 0;
  static constexpr uint8_t kVelocityFrameNed = 1;
  static constexpr uint8_t kVelocityFrameFrd = 2;
  static constexpr uint8_t kVelocityFrameBodyFrd = 3;

  uint64_t timestamp = 0;         ///< µs, time since PX4 system start (or synced companion time)
  uint64_t timestamp_sample = 0;  ///< µs, time the data was sampled
  uint8_t pose_frame = kPoseFrameUnknown;
  std::array<float, 3> position{};  ///< m in pose_frame; NaN = invalid
  /// w, x, y, z: rotation FRD body -> pose_frame; q[0] = NaN marks it invalid.
  std::array<float, 4> q{std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f, 0.f};
  uint8_t velocity_frame = kVelocityFrameUnknown;
  std::array<float, 3> velocity{};              ///< m/s in velocity_frame
  std::array<float, 3> angular_velocity{};      ///< rad/s, body FRD
  std::array<float, 3> position_variance{};     ///< m²
  std::array<float, 3> orientation_variance{};  ///< rad², body frame
  std::array<float, 3> velocity_variance{};     ///< m²/s²
  uint8_t reset_counter = 0;                    ///< bump on position/attitude jumps
  int8_t quality = 0;

  /// Bitwise field equality (NaN == NaN), so round-trip tests can compare invalid markers.
  friend bool operator==(const VehicleOdometry& a, const VehicleOdometry& b) {
    return a.timestamp == b.timestamp && a.timestamp_sample == b.timestamp_sample &&
           a.pose_frame == b.pose_frame && same_bits(a.position, b.position) &&
           same_bits(a.q, b.q) && a.velocity_frame == b.velocity_frame &&
           same_bits(a.velocity, b.velocity) && same_bits(a.angular_velocity, b.angular_velocity) &&
           same_bits(a.position_variance, b.position_variance) &&
           same_bits(a.orientation_variance, b.orientation_variance) &&
           same_bits(a.velocity_variance, b.velocity_variance) &&
           a.reset_counter == b.reset_counter && a.quality == b.quality;
  }

 private:
  template <std::size_t N>
  static bool same_bits(const std::array<float, N>& a, const std::array<float, N>& b) {
    for (std::size_t i = 0; i < N; ++i) {
      if (std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i])) return false;
    }
    return true;
  }
};

}  // namespace frlio::io::msg
