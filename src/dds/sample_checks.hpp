// Checks a received sample must pass before it is handed to the application: it decodes with our
// bounds-checked CDR decoder, its fields agree (CustomMsg point_num, PointCloud2 sizes) and the
// values a consumer relies on are finite.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "io/codec/decode_result.hpp"
#include "io/codec/message_types.hpp"

namespace frlio::dds {

enum class SampleReject : uint8_t {
  kNone = 0,
  kDecode,        ///< not decodable as the topic type (truncated, bad lengths, ...)
  kInconsistent,  ///< decodes, but fields disagree (point_num vs points, cloud sizes)
  kNonFinite,     ///< NaN/Inf where a consumer needs a number
};

/// Short stable name ("decode", "inconsistent", "non_finite").
const char* to_string(SampleReject reject);

struct SampleCheck {
  SampleReject reject = SampleReject::kNone;
  std::string detail;  ///< e.g. "points: point_num 10 != 3 points", "angular_velocity.x is NaN"
  [[nodiscard]] bool ok() const { return reject == SampleReject::kNone; }
};

/// Non-finite values that matter, per type: Imu angular_velocity/linear_acceleration/orientation;
/// Odometry and PoseStamped pose and twist; Path poses; CustomMsg point x, y, z; TFMessage
/// transforms. VehicleOdometry is not checked (NaN is PX4's "invalid" marker). Instantiated for
/// the topic types of supported_ros_types().
template <io::codec::CodecMessage T>
SampleCheck check_finite(const T& m);

/// Decodes `cdr` into `out` and runs check_consistency + check_finite.
template <io::codec::CodecMessage T>
SampleCheck decode_and_check(std::span<const uint8_t> cdr, T& out);

}  // namespace frlio::dds
