// A DDS reader for one ROS 2 topic. Samples are taken as serialized XCDR1 bytes (exactly what the
// writer sent, encapsulation header included) and optionally decoded with our codec; samples that
// fail the checks of sample_checks.hpp are dropped and counted, never handed out.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dds/endpoint_status.hpp"
#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "dds/ros2_names.hpp"
#include "dds/sample_checks.hpp"
#include "io/codec/message_types.hpp"

namespace frlio::dds {

struct ReceivedSample {
  std::vector<uint8_t> cdr;     ///< XCDR1 incl. 4-byte header
  int64_t source_time_ns = 0;   ///< writer's source timestamp
  int64_t receive_time_ns = 0;  ///< CLOCK_REALTIME when taken
};

struct SubscriberStats {
  uint64_t received = 0;  ///< samples taken from DDS
  uint64_t accepted = 0;  ///< handed out by take<T>
  uint64_t rejected_decode = 0;
  uint64_t rejected_inconsistent = 0;
  uint64_t rejected_non_finite = 0;
  std::string last_reject;  ///< detail of the latest rejected sample
  [[nodiscard]] uint64_t rejected() const {
    return rejected_decode + rejected_inconsistent + rejected_non_finite;
  }
};

class Subscriber {
 public:
  /// Inputs default to reliable; pass sensor_data_qos() for best-effort sensor topics. Throws
  /// DdsError for an unsupported type or a bad topic name.
  Subscriber(Participant& participant, std::string ros_topic, std::string ros_type,
             const QosProfile& qos = ros_default_qos());
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Blocks until a sample is available or `timeout` passes; true if data is available.
  bool wait(std::chrono::milliseconds timeout);

  /// Takes up to `max_samples` samples as bytes, appending to `out`. Returns how many.
  std::size_t take_cdr(std::vector<ReceivedSample>& out, std::size_t max_samples = 64);

  /// Takes samples, decodes and checks them; appends the good ones to `out` (with their source
  /// times to `source_times_ns` if given). Rejects are counted in stats(). Throws DdsError if T is
  /// not the topic type.
  template <io::codec::CodecMessage T>
  std::size_t take(std::vector<T>& out, std::vector<int64_t>* source_times_ns = nullptr,
                   std::size_t max_samples = 64) {
    if (ros_type_ != io::codec::ros2_type_name<T>()) {
      throw DdsError("dds: " + ros_topic_ + " carries " + ros_type_ + ", not " +
                     io::codec::ros2_type_name<T>());
    }
    batch_.clear();
    take_cdr(batch_, max_samples);
    std::size_t n = 0;
    for (const ReceivedSample& s : batch_) {
      T m;
      if (!count_check(decode_and_check(s.cdr, m))) continue;
      out.push_back(std::move(m));
      if (source_times_ns != nullptr) source_times_ns->push_back(s.source_time_ns);
      ++n;
    }
    return n;
  }

  [[nodiscard]] MatchResult wait_for_publishers(std::chrono::milliseconds timeout,
                                                int32_t min_publishers = 1) const;
  [[nodiscard]] EndpointStatus status() const;
  [[nodiscard]] const SubscriberStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& ros_topic() const { return ros_topic_; }
  [[nodiscard]] const std::string& ros_type() const { return ros_type_; }

 private:
  /// Counts a check outcome; true if the sample is accepted.
  bool count_check(const SampleCheck& check);

  std::string ros_topic_;
  std::string ros_type_;
  int32_t topic_ = 0;
  int32_t reader_ = 0;
  int32_t waitset_ = 0;
  int32_t condition_ = 0;
  SubscriberStats stats_;
  std::vector<ReceivedSample> batch_;
};

}  // namespace frlio::dds
