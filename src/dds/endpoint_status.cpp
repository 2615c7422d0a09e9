#include "dds/endpoint_status.hpp"

#include <thread>

#include <dds/dds.h>

#include "dds/qos_internal.hpp"

namespace frlio::dds {
namespace {

std::string format_seconds(std::chrono::milliseconds d) {
  const auto ms = d.count();
  if (ms % 1000 == 0) return std::to_string(ms / 1000) + " s";
  return std::to_string(ms) + " ms";
}

}  // namespace

EndpointStatus endpoint_status(EndpointKind kind, int32_t entity) {
  EndpointStatus out;
  if (kind == EndpointKind::kWriter) {
    dds_publication_matched_status_t m{};
    if (dds_get_publication_matched_status(entity, &m) == DDS_RETCODE_OK) {
      out.matched = static_cast<int32_t>(m.current_count);
    }
    dds_offered_incompatible_qos_status_t q{};
    if (dds_get_offered_incompatible_qos_status(entity, &q) == DDS_RETCODE_OK) {
      out.incompatible_qos_total = static_cast<int32_t>(q.total_count);
      if (q.total_count > 0)
        out.incompatible_policy =
            qos_policy_name(static_cast<dds_qos_policy_id_t>(q.last_policy_id));
    }
  } else {
    dds_subscription_matched_status_t m{};
    if (dds_get_subscription_matched_status(entity, &m) == DDS_RETCODE_OK) {
      out.matched = static_cast<int32_t>(m.current_count);
    }
    dds_requested_incompatible_qos_status_t q{};
    if (dds_get_requested_incompatible_qos_status(entity, &q) == DDS_RETCODE_OK) {
      out.incompatible_qos_total = static_cast<int32_t>(q.total_count);
      if (q.total_count > 0)
        out.incompatible_policy =
            qos_policy_name(static_cast<dds_qos_policy_id_t>(q.last_policy_id));
    }
  }
  return out;
}

MatchResult wait_for_match(EndpointKind kind, int32_t entity, const std::string& ros_topic,
                           std::chrono::milliseconds timeout, int32_t min_matched) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  MatchResult r;
  for (;;) {
    r.status = endpoint_status(kind, entity);
    if (r.status.matched >= min_matched || r.status.incompatible_qos_total > 0) break;
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.ok = r.status.matched >= min_matched && r.status.incompatible_qos_total == 0;
  if (r.status.incompatible_qos_total > 0) {
    r.message = "QoS mismatch on " + ros_topic + ": " + r.status.incompatible_policy + " (" +
                std::to_string(r.status.incompatible_qos_total) + " incompatible " +
                (kind == EndpointKind::kWriter ? "reader" : "writer") + "(s))";
  } else if (!r.ok) {
    r.message = std::string("no ") + (kind == EndpointKind::kWriter ? "subscriber" : "publisher") +
                " matched " + ros_topic + " within " + format_seconds(timeout);
  }
  return r;
}

}  // namespace frlio::dds
