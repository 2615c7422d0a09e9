#include "dds/participant.hpp"

#include <dds/dds.h>

#include "dds/ros2_names.hpp"

namespace frlio::dds {

std::string cyclone_config_xml(const ParticipantOptions& options) {
  if (!options.localhost_only && options.network_interface.empty()) return "";
  const std::string iface = options.localhost_only ? "lo" : options.network_interface;
  std::string xml = "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General>";
  xml += "<Interfaces><NetworkInterface name=\"" + iface + "\"/></Interfaces>";
  if (options.localhost_only) xml += "<AllowMulticast>false</AllowMulticast>";
  xml += "</General>";
  if (options.localhost_only) {
    // lo is not multicast-capable: SPDP goes unicast to 127.0.0.1 ports of participant indices
    // 0..MaxAutoParticipantIndex, so every participant needs an index (interop.md §2 pitfalls).
    xml += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
           std::to_string(options.max_auto_participant_index) +
           "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
  }
  xml += "</Domain></CycloneDDS>";
  return xml;
}

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  const std::string xml = cyclone_config_xml(options);
  const dds_entity_t domain =
      dds_create_domain(options.domain_id, xml.empty() ? nullptr : xml.c_str());
  if (domain > 0) {
    domain_ = domain;
  } else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not-met: exists already, share it
    throw DdsError("dds: cannot create domain " + std::to_string(options.domain_id) + ": " +
                   dds_strretcode(domain));
  }
  participant_ = dds_create_participant(options.domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    if (domain_ > 0) dds_delete(domain_);
    throw DdsError("dds: cannot create a participant on domain " +
                   std::to_string(options.domain_id) + ": " + dds_strretcode(rc));
  }
}

Participant::~Participant() {
  dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

}  // namespace frlio::dds
