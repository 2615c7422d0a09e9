// A Fast DDS participant restricted to loopback (UDPv4 on 127.0.0.1 only, no shared memory,
// unicast discovery to the localhost ports of participant indices 0..31 — where Cyclone's
// localhost config also looks), with ROS 2 default QoS helpers and small polling helpers.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace frlio::fastdds_test {

/// rmw_qos_profile_default: reliable, volatile, keep last 10 (data sharing off: unbounded types).
eprosima::fastdds::dds::DataWriterQos ros_default_writer_qos();
eprosima::fastdds::dds::DataReaderQos ros_default_reader_qos();

/// Owns one Fast DDS DomainParticipant with a publisher and a subscriber; every entity created
/// through it is deleted with it.
class LoopbackParticipant {
 public:
  /// Throws std::runtime_error if Fast DDS cannot create the participant.
  explicit LoopbackParticipant(uint32_t domain_id);
  ~LoopbackParticipant();
  LoopbackParticipant(const LoopbackParticipant&) = delete;
  LoopbackParticipant& operator=(const LoopbackParticipant&) = delete;

  /// Registers `type` (once per type name) and creates the DDS topic, e.g. "rt/odom".
  eprosima::fastdds::dds::Topic* topic(const std::string& dds_topic,
                                       eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* writer(eprosima::fastdds::dds::Topic* topic,
                                             const eprosima::fastdds::dds::DataWriterQos& qos);
  eprosima::fastdds::dds::DataReader* reader(eprosima::fastdds::dds::Topic* topic,
                                             const eprosima::fastdds::dds::DataReaderQos& qos);

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

/// Polls until the writer has at least one matched reader; false on timeout.
bool wait_for_reader(eprosima::fastdds::dds::DataWriter* writer, std::chrono::milliseconds timeout);
/// Polls until the reader has at least one matched writer; false on timeout.
bool wait_for_writer(eprosima::fastdds::dds::DataReader* reader, std::chrono::milliseconds timeout);

}  // namespace frlio::fastdds_test
