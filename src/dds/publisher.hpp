// A DDS writer for one ROS 2 topic: samples go out as XCDR1 bytes produced by our CDR codec, on
// the DDS topic "rt/<name>" with the exact ROS 2 type name, so ROS 2 nodes see a normal topic.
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
#include "io/codec/cdr.hpp"
#include "io/codec/message_types.hpp"

namespace frlio::dds {

/// Outcome of one publish: rejected bytes (not valid CDR for the type) or a DDS write error.
struct PublishResult {
  bool ok = false;
  std::string error;  ///< "" when ok
  explicit operator bool() const { return ok; }
};

class Publisher {
 public:
  /// `ros_topic` like "/odom", `ros_type` like "nav_msgs/msg/Odometry" (see
  /// supported_ros_types()). Throws DdsError for an unsupported type, a bad topic name, or a topic
  /// that exists with another type in this participant.
  Publisher(Participant& participant, std::string ros_topic, std::string ros_type,
            const QosProfile& qos = ros_default_qos());
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Publishes XCDR1 bytes (4-byte encapsulation header included, either endianness). The bytes
  /// are validated against the type's layout first; invalid ones are counted and not sent.
  PublishResult publish_cdr(std::span<const uint8_t> cdr);

  /// Encodes `m` with the io codec and publishes it. Throws DdsError if T is not the topic type.
  template <io::codec::CodecMessage T>
  PublishResult publish(const T& m) {
    if (ros_type_ != io::codec::ros2_type_name<T>()) {
      throw DdsError("dds: " + ros_topic_ + " carries " + ros_type_ + ", not " +
                     io::codec::ros2_type_name<T>());
    }
    io::codec::encode_cdr(m, scratch_);
    return publish_cdr(scratch_);
  }

  /// Waits until `min_subscribers` readers match (or a QoS mismatch shows up).
  [[nodiscard]] MatchResult wait_for_subscribers(std::chrono::milliseconds timeout,
                                                 int32_t min_subscribers = 1) const;
  [[nodiscard]] EndpointStatus status() const;

  [[nodiscard]] const std::string& ros_topic() const { return ros_topic_; }
  [[nodiscard]] const std::string& ros_type() const { return ros_type_; }
  [[nodiscard]] uint64_t published() const { return published_; }
  [[nodiscard]] uint64_t rejected() const { return rejected_; }

 private:
  std::string ros_topic_;
  std::string ros_type_;
  const void* descriptor_ = nullptr;  ///< dds_topic_descriptor_t of the type
  int32_t topic_ = 0;
  int32_t writer_ = 0;
  std::vector<uint8_t> scratch_;          ///< encode buffer of publish<T>
  std::vector<uint8_t> payload_;          ///< normalised copy of the payload
  std::vector<std::max_align_t> sample_;  ///< the type's C sample, rebuilt per publish
  uint64_t published_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace frlio::dds
