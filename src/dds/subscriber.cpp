#include "dds/subscriber.hpp"

#include <array>
#include <ctime>

#include <dds/ddsi/ddsi_serdata.h>

#include "dds/qos_internal.hpp"
#include "dds/topic_entities.hpp"

namespace frlio::dds {
namespace {

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr std::size_t kTakeBatch = 16;

}  // namespace

Subscriber::Subscriber(Participant& participant, std::string ros_topic, std::string ros_type,
                       const QosProfile& qos)
    : ros_topic_(std::move(ros_topic)), ros_type_(std::move(ros_type)) {
  const TopicEntity t = create_ros_topic(participant.handle(), ros_topic_, ros_type_);
  topic_ = t.topic;
  const QosPtr q = make_endpoint_qos(qos);
  reader_ = dds_create_reader(participant.handle(), topic_, q.get(), nullptr);
  if (reader_ < 0) {
    const dds_return_t rc = reader_;
    dds_delete(topic_);
    throw DdsError("dds: cannot create a reader on " + ros_topic_ + ": " + dds_strretcode(rc));
  }
  condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
  waitset_ = dds_create_waitset(participant.handle());
  dds_waitset_attach(waitset_, condition_, reader_);
}

Subscriber::~Subscriber() {
  dds_delete(waitset_);
  dds_delete(condition_);
  dds_delete(reader_);
  dds_delete(topic_);
}

bool Subscriber::wait(std::chrono::milliseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout.count()));
  return n > 0;
}

std::size_t Subscriber::take_cdr(std::vector<ReceivedSample>& out, std::size_t max_samples) {
  std::size_t total = 0;
  std::array<ddsi_serdata*, kTakeBatch> bufs{};
  std::array<dds_sample_info_t, kTakeBatch> infos{};
  while (total < max_samples) {
    const auto want = static_cast<uint32_t>(std::min(kTakeBatch, max_samples - total));
    const dds_return_t n = dds_takecdr(reader_, bufs.data(), want, infos.data(), DDS_ANY_STATE);
    if (n <= 0) break;
    const int64_t now = realtime_ns();
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        ReceivedSample s;
        const uint32_t size = ddsi_serdata_size(bufs[i]);
        s.cdr.resize(size);
        ddsi_serdata_to_ser(bufs[i], 0, size, s.cdr.data());
        s.source_time_ns = infos[i].source_timestamp;
        s.receive_time_ns = now;
        out.push_back(std::move(s));
        ++stats_.received;
        ++total;
      }
      ddsi_serdata_unref(bufs[i]);
    }
    if (static_cast<uint32_t>(n) < want) break;
  }
  return total;
}

bool Subscriber::count_check(const SampleCheck& check) {
  switch (check.reject) {
    case SampleReject::kNone:
      ++stats_.accepted;
      return true;
    case SampleReject::kDecode:
      ++stats_.rejected_decode;
      break;
    case SampleReject::kInconsistent:
      ++stats_.rejected_inconsistent;
      break;
    case SampleReject::kNonFinite:
      ++stats_.rejected_non_finite;
      break;
  }
  stats_.last_reject = ros_topic_ + ": " + check.detail;
  return false;
}

MatchResult Subscriber::wait_for_publishers(std::chrono::milliseconds timeout,
                                            int32_t min_publishers) const {
  return wait_for_match(EndpointKind::kReader, reader_, ros_topic_, timeout, min_publishers);
}

EndpointStatus Subscriber::status() const {
  return endpoint_status(EndpointKind::kReader, reader_);
}

}  // namespace frlio::dds
