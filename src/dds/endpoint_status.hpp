// Matching state of a reader or writer, and waiting for a match with a clear failure message
// ("no subscriber matched /odom within 2 s", "QoS mismatch on /x: reliability (1 incompatible
// writer(s)); this reader requests reliable, the writer offers best_effort (...)").
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace frlio::dds {

struct EndpointStatus {
  int32_t matched = 0;                 ///< remote endpoints currently matched
  int32_t incompatible_qos_total = 0;  ///< endpoints of the topic rejected for QoS, so far
  std::string incompatible_policy;     ///< last policy that did not match ("" if none)
  /// What the two sides disagree on and what to change, e.g. "this reader requests reliable, the
  /// writer offers best_effort (subscribe with the sensor-data profile)"; "" if none.
  std::string incompatible_detail;
};

/// Outcome of waiting for a match. ok == false carries the reason in `message`.
struct MatchResult {
  bool ok = false;
  std::string message;
  EndpointStatus status;
  explicit operator bool() const { return ok; }
};

enum class EndpointKind : uint8_t { kWriter, kReader };

/// Current status of a Cyclone reader/writer handle.
EndpointStatus endpoint_status(EndpointKind kind, int32_t entity);

/// Polls until `min_matched` remote endpoints match or `timeout` passes. A QoS mismatch seen while
/// waiting is named in the message even if something else matched.
MatchResult wait_for_match(EndpointKind kind, int32_t entity, const std::string& ros_topic,
                           std::chrono::milliseconds timeout, int32_t min_matched = 1);

}  // namespace frlio::dds
