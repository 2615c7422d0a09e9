#include "fastdds_loopback.hpp"

#include <memory>
#include <stdexcept>
#include <thread>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

namespace frlio::fastdds_test {
namespace dds = eprosima::fastdds::dds;
namespace {

/// RTPS well-known port mapping: metatraffic unicast = PB + DG·domain + d1 + PG·participant.
constexpr uint32_t kPortBase = 7400, kDomainGain = 250, kParticipantGain = 2, kUnicastOffset = 10;
/// Same reach as Cyclone's localhost config (MaxAutoParticipantIndex 32).
constexpr uint32_t kMaxParticipantIndex = 32;

dds::DomainParticipantQos loopback_qos(uint32_t domain_id) {
  dds::DomainParticipantQos qos;
  qos.name("frlio_fastdds_test");
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().use_builtin_transports = false;  // no SHM: it only reaches Fast DDS peers
  qos.transport().user_transports.push_back(udp);
  for (uint32_t index = 0; index < kMaxParticipantIndex; ++index) {
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    peer.port = kPortBase + kDomainGain * domain_id + kUnicastOffset + kParticipantGain * index;
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  return qos;
}

template <class Qos>
void set_ros_default(Qos& qos) {
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 10;
  qos.data_sharing().off();
}

template <class Ready>
bool poll_until(std::chrono::milliseconds timeout, Ready ready) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace

dds::DataWriterQos ros_default_writer_qos() {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  set_ros_default(qos);
  return qos;
}

dds::DataReaderQos ros_default_reader_qos() {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  set_ros_default(qos);
  return qos;
}

LoopbackParticipant::LoopbackParticipant(uint32_t domain_id) {
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(domain_id), loopback_qos(domain_id));
  if (participant_ == nullptr) {
    throw std::runtime_error("Fast DDS: cannot create a participant on domain " +
                             std::to_string(domain_id));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw std::runtime_error("Fast DDS: cannot create a publisher/subscriber");
  }
}

LoopbackParticipant::~LoopbackParticipant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* LoopbackParticipant::topic(const std::string& dds_topic, dds::TypeSupport type) {
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS: cannot register type " + type.get_type_name());
  }
  dds::Topic* t =
      participant_->create_topic(dds_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("Fast DDS: cannot create topic " + dds_topic);
  return t;
}

dds::DataWriter* LoopbackParticipant::writer(dds::Topic* topic, const dds::DataWriterQos& qos) {
  dds::DataWriter* w = publisher_->create_datawriter(topic, qos);
  if (w == nullptr) throw std::runtime_error("Fast DDS: cannot create a writer");
  return w;
}

dds::DataReader* LoopbackParticipant::reader(dds::Topic* topic, const dds::DataReaderQos& qos) {
  dds::DataReader* r = subscriber_->create_datareader(topic, qos);
  if (r == nullptr) throw std::runtime_error("Fast DDS: cannot create a reader");
  return r;
}

bool wait_for_reader(dds::DataWriter* writer, std::chrono::milliseconds timeout) {
  return poll_until(timeout, [writer] {
    dds::PublicationMatchedStatus s;
    return writer->get_publication_matched_status(s) == ReturnCode_t::RETCODE_OK &&
           s.current_count > 0;
  });
}

bool wait_for_writer(dds::DataReader* reader, std::chrono::milliseconds timeout) {
  return poll_until(timeout, [reader] {
    dds::SubscriptionMatchedStatus s;
    return reader->get_subscription_matched_status(s) == ReturnCode_t::RETCODE_OK &&
           s.current_count > 0;
  });
}

}  // namespace frlio::fastdds_test
