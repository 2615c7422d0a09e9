// A DDS domain participant configured in code: domain id, network interface, localhost-only mode.
// The Cyclone configuration is passed to dds_create_domain as a string; the environment
// (CYCLONEDDS_URI) is only consulted when no option asks for a specific configuration.
#pragma once

#include <cstdint>
#include <string>

namespace frlio::dds {

struct ParticipantOptions {
  uint32_t domain_id = 0;         ///< ROS_DOMAIN_ID
  std::string network_interface;  ///< e.g. "eth0"; empty = Cyclone's choice
  bool localhost_only = false;    ///< loopback only, unicast discovery to 127.0.0.1 (interop §2)
  int max_auto_participant_index = 32;  ///< participants per host reachable on loopback
};

/// The Cyclone XML configuration for `options` ("" when neither an interface nor localhost-only
/// is requested: then Cyclone reads CYCLONEDDS_URI / its defaults).
std::string cyclone_config_xml(const ParticipantOptions& options);

/// Owns a DDS participant (and the domain instance if this participant created it). Participants
/// created in one process with the same domain id share the first one's configuration, and the
/// first one must outlive the others (deleting it deletes the domain). Not copyable.
class Participant {
 public:
  /// Throws DdsError naming the domain and Cyclone's error if the domain cannot be created.
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] int32_t handle() const { return participant_; }
  [[nodiscard]] const ParticipantOptions& options() const { return options_; }

 private:
  ParticipantOptions options_;
  int32_t domain_ = 0;  ///< 0 when the domain already existed in this process
  int32_t participant_ = 0;
};

}  // namespace frlio::dds
