#include "dds/publisher.hpp"

#include <bit>
#include <cstring>

#include <dds/ddsi/ddsi_cdrstream.h>

#include "dds/qos_internal.hpp"
#include "dds/topic_entities.hpp"

namespace frlio::dds {
namespace {
constexpr uint32_t kXcdr1 = 1;  // CDR_ENC_VERSION_1
}  // namespace

Publisher::Publisher(Participant& participant, std::string ros_topic, std::string ros_type,
                     const QosProfile& qos)
    : ros_topic_(std::move(ros_topic)), ros_type_(std::move(ros_type)) {
  const TopicEntity t = create_ros_topic(participant.handle(), ros_topic_, ros_type_);
  topic_ = t.topic;
  descriptor_ = t.type->descriptor;
  const QosPtr q = make_endpoint_qos(qos);
  writer_ = dds_create_writer(participant.handle(), topic_, q.get(), nullptr);
  if (writer_ < 0) {
    const dds_return_t rc = writer_;
    throw DdsError("dds: cannot create a writer on " + ros_topic_ + ": " + dds_strretcode(rc));
  }
}

Publisher::~Publisher() {
  dds_delete(writer_);
  // The topic is shared by every endpoint of this name in the participant; Cyclone keeps it
  // alive while other readers/writers use it.
  dds_delete(topic_);
}

PublishResult Publisher::publish_cdr(std::span<const uint8_t> cdr) {
  const auto* desc = static_cast<const dds_topic_descriptor_t*>(descriptor_);
  PublishResult r;
  if (cdr.size() < 4 || cdr[0] != 0 || (cdr[1] != 0 && cdr[1] != 1)) {
    ++rejected_;
    r.error = ros_topic_ + ": not XCDR1 (bad encapsulation header)";
    return r;
  }
  if (cdr.size() > UINT32_MAX) {
    ++rejected_;
    r.error = ros_topic_ + ": sample of " + std::to_string(cdr.size()) + " bytes is too large";
    return r;
  }
  // Validate (bounds, sequence lengths, string terminators) and bring to host byte order; this is
  // the check Cyclone applies to samples arriving from the network.
  payload_.assign(cdr.begin() + 4, cdr.end());
  const bool little = cdr[1] == 1;
  const bool bswap = little != (std::endian::native == std::endian::little);
  uint32_t offset = 0;
  if (payload_.empty() || dds_stream_normalize_data(reinterpret_cast<char*>(payload_.data()),
                                                    &offset, static_cast<uint32_t>(payload_.size()),
                                                    bswap, kXcdr1, desc->m_ops) == nullptr) {
    ++rejected_;
    r.error = ros_topic_ + ": sample of " + std::to_string(cdr.size()) + " bytes is not a valid " +
              ros_type_;
    return r;
  }
  sample_.assign((desc->m_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t),
                 std::max_align_t{});
  std::memset(sample_.data(), 0, sample_.size() * sizeof(std::max_align_t));
  dds_istream_t is;
  dds_istream_init(&is, offset, payload_.data(), kXcdr1);
  dds_stream_read(&is, reinterpret_cast<char*>(sample_.data()), desc->m_ops);
  dds_istream_fini(&is);
  const dds_return_t rc = dds_write(writer_, sample_.data());
  dds_stream_free_sample(sample_.data(), desc->m_ops);
  if (rc != DDS_RETCODE_OK) {
    r.error = ros_topic_ + ": write failed: " + dds_strretcode(rc);
    return r;
  }
  ++published_;
  r.ok = true;
  return r;
}

MatchResult Publisher::wait_for_subscribers(std::chrono::milliseconds timeout,
                                            int32_t min_subscribers) const {
  return wait_for_match(EndpointKind::kWriter, writer_, ros_topic_, timeout, min_subscribers);
}

EndpointStatus Publisher::status() const {
  return endpoint_status(EndpointKind::kWriter, writer_);
}

}  // namespace frlio::dds
