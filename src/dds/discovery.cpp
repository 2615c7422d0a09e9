#include "dds/discovery.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <utility>

#include <dds/dds.h>

#include "dds/ros2_names.hpp"

namespace frlio::dds {

TopicDiscovery::TopicDiscovery(Participant& participant, bool include_own)
    : participant_(participant.handle()), include_own_(include_own) {
  reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (reader_ < 0) {
    throw DdsError(std::string("dds: cannot read DCPSPublication: ") + dds_strretcode(reader_));
  }
}

TopicDiscovery::~TopicDiscovery() {
  dds_delete(reader_);
}

std::vector<DiscoveredTopic> TopicDiscovery::poll() {
  dds_guid_t own{};
  dds_get_guid(participant_, &own);
  std::map<std::pair<std::string, std::string>, DiscoveredTopic> found;
  // dds_read keeps the samples (one per publication instance), so every poll sees all alive
  // publications. kMaxPublications bounds one poll; more are left for a later one.
  constexpr std::size_t kMaxPublications = 1024;
  std::vector<void*> samples(kMaxPublications, nullptr);
  std::vector<dds_sample_info_t> infos(kMaxPublications);
  const uint32_t mask = DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE;
  const dds_return_t n =
      dds_read_mask_wl(reader_, samples.data(), infos.data(), kMaxPublications, mask);
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    if (!include_own_ && std::memcmp(ep->participant_key.v, own.v, sizeof(own.v)) == 0) continue;
    const auto ros_topic = dds_topic_to_ros(ep->topic_name ? ep->topic_name : "");
    if (!ros_topic) continue;
    const std::string dds_type = ep->type_name ? ep->type_name : "";
    DiscoveredTopic& t = found[{*ros_topic, dds_type}];
    t.ros_topic = *ros_topic;
    t.dds_type = dds_type;
    t.ros_type = dds_type_to_ros(dds_type).value_or("");
    ++t.publishers;
    dds_reliability_kind_t kind{};
    dds_duration_t blocking = 0;
    if (ep->qos != nullptr && dds_qget_reliability(ep->qos, &kind, &blocking) &&
        kind == DDS_RELIABILITY_BEST_EFFORT) {
      t.reliable = false;
    }
  }
  if (n > 0) dds_return_loan(reader_, samples.data(), n);
  std::vector<DiscoveredTopic> out;
  out.reserve(found.size());
  for (auto& [key, t] : found) out.push_back(std::move(t));
  return out;
}

}  // namespace frlio::dds
