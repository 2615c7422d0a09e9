#include "dds/qos.hpp"

#include "dds/qos_internal.hpp"

namespace frlio::dds {

std::string_view to_string(Reliability reliability) {
  return reliability == Reliability::kReliable ? "reliable" : "best_effort";
}

QosPtr make_endpoint_qos(const QosProfile& profile) {
  QosPtr q(dds_create_qos());
  if (profile.reliability == Reliability::kReliable) {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  } else {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(q.get(), profile.durability == Durability::kVolatile
                                   ? DDS_DURABILITY_VOLATILE
                                   : DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, profile.depth > 0 ? profile.depth : 1);
  dds_qset_writer_data_lifecycle(q.get(), false);  // rmw_cyclonedds: no autodispose
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q.get(), 1, &xcdr1);
  return q;
}

const char* qos_policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "destination_order";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "latency_budget";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "partition";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data_representation";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return "type_consistency";
    default:
      return "other";
  }
}

}  // namespace frlio::dds
