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

const char* durability_name(dds_durability_kind_t kind) {
  switch (kind) {
    case DDS_DURABILITY_VOLATILE:
      return "volatile";
    case DDS_DURABILITY_TRANSIENT_LOCAL:
      return "transient_local";
    case DDS_DURABILITY_TRANSIENT:
      return "transient";
    case DDS_DURABILITY_PERSISTENT:
      return "persistent";
  }
  return "unknown";
}

/// What the two sides disagree on, from this endpoint's own QoS (the remote side's follows: a
/// reliability mismatch always pairs a reliable reader with a best-effort writer).
std::string mismatch_detail(EndpointKind kind, int32_t entity, dds_qos_policy_id_t policy) {
  QosPtr own(dds_create_qos());
  if (dds_get_qos(entity, own.get()) != DDS_RETCODE_OK) return "";
  const bool reader = kind == EndpointKind::kReader;
  switch (policy) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return reader ? "this reader requests reliable, the writer offers best_effort (subscribe "
                      "with the sensor-data profile to accept it)"
                    : "this writer offers best_effort, a reader requests reliable";
    case DDS_DURABILITY_QOS_POLICY_ID: {
      dds_durability_kind_t d = DDS_DURABILITY_VOLATILE;
      dds_qget_durability(own.get(), &d);
      return reader ? std::string("this reader requests ") + durability_name(d) +
                          ", the writer offers less (a volatile writer never matches a "
                          "transient_local reader)"
                    : std::string("this writer offers ") + durability_name(d) +
                          ", a reader requests more";
    }
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return std::string("the ") + (reader ? "writer" : "reader") +
             " uses a data representation other than XCDR1 (XCDR2, e.g. @appendable types); "
             "ROS 2 types are @final XCDR1";
    default:
      return "";
  }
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
      if (q.total_count > 0) {
        const auto policy = static_cast<dds_qos_policy_id_t>(q.last_policy_id);
        out.incompatible_policy = qos_policy_name(policy);
        out.incompatible_detail = mismatch_detail(kind, entity, policy);
      }
    }
  } else {
    dds_subscription_matched_status_t m{};
    if (dds_get_subscription_matched_status(entity, &m) == DDS_RETCODE_OK) {
      out.matched = static_cast<int32_t>(m.current_count);
    }
    dds_requested_incompatible_qos_status_t q{};
    if (dds_get_requested_incompatible_qos_status(entity, &q) == DDS_RETCODE_OK) {
      out.incompatible_qos_total = static_cast<int32_t>(q.total_count);
      if (q.total_count > 0) {
        const auto policy = static_cast<dds_qos_policy_id_t>(q.last_policy_id);
        out.incompatible_policy = qos_policy_name(policy);
        out.incompatible_detail = mismatch_detail(kind, entity, policy);
      }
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
    if (!r.status.incompatible_detail.empty()) r.message += "; " + r.status.incompatible_detail;
  } else if (!r.ok) {
    r.message = std::string("no ") + (kind == EndpointKind::kWriter ? "subscriber" : "publisher") +
                " matched " + ros_topic + " within " + format_seconds(timeout);
  }
  return r;
}

}  // namespace frlio::dds
