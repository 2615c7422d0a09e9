// Internal: QosProfile -> Cyclone dds_qos_t. Include only from frlio_dds .cpp files.
#pragma once

#include <memory>

#include <dds/dds.h>

#include "dds/qos.hpp"

namespace frlio::dds {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// A Cyclone QoS object for endpoints (reader or writer) with `profile`.
QosPtr make_endpoint_qos(const QosProfile& profile);

/// Name of a DDS QoS policy id ("reliability", "durability", ...), for mismatch messages.
const char* qos_policy_name(dds_qos_policy_id_t id);

}  // namespace frlio::dds
