// ROS 1 encode/decode instantiations and ROS 1 -> CDR transcoding (see ros1.hpp).
#include "io/codec/ros1.hpp"

#include <utility>

#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/codec/wire_visitors.hpp"

namespace frlio::io::codec {

template <CodecMessage T>
void encode_ros1(const T& m, std::vector<uint8_t>& out, uint32_t header_seq) {
  out.clear();
  WireWriter w(out, kRos1Layout);
  detail::EncodeVisitor<detail::Dialect::kRos1> v(w, header_seq);
  v.encode(m);
}

template <CodecMessage T>
DecodeResult decode_ros1(std::span<const uint8_t> bytes, T& out, uint32_t* header_seq) {
  WireReader r(bytes, kRos1Layout);
  detail::DecodeVisitor<detail::Dialect::kRos1> v(r);
  v.decode(out);
  if (header_seq != nullptr) *header_seq = v.header_seq;
  if (r.finish(0)) return check_consistency(out);
  DecodeResult result = r.result();
  if (!v.failed_path().empty()) result.field = v.failed_path();
  return result;
}

#define FRLIO_INSTANTIATE(Type, name)                                                      \
  template void encode_ros1<msg::Type>(const msg::Type&, std::vector<uint8_t>&, uint32_t); \
  template DecodeResult decode_ros1<msg::Type>(std::span<const uint8_t>, msg::Type&, uint32_t*);
FRLIO_CODEC_FOR_EACH_MESSAGE(FRLIO_INSTANTIATE)
#undef FRLIO_INSTANTIATE

namespace {

template <CodecMessage T>
TranscodeResult transcode_as(std::span<const uint8_t> bytes, Endian endian) {
  TranscodeResult out;
  out.ros2_type = ros2_type_name<T>();
  T m;
  out.status = decode_ros1(bytes, m);
  if (out.status.ok() || out.status.error == DecodeError::kInconsistent) {
    encode_cdr(m, out.cdr, endian);
  }
  return out;
}

using TranscodeFn = TranscodeResult (*)(std::span<const uint8_t>, Endian);

/// ROS 2 type name -> transcoder, for every type that exists in ROS 1 (not px4_msgs).
TranscodeFn find_transcoder(std::string_view ros2_type) {
  struct Entry {
    const char* ros2_type;
    TranscodeFn fn;
  };
  static constexpr Entry kTable[] = {
#define FRLIO_ENTRY(Type, name) {name, &transcode_as<msg::Type>},
      FRLIO_CODEC_FOR_EACH_MESSAGE(FRLIO_ENTRY)
#undef FRLIO_ENTRY
  };
  if (ros2_type == "px4_msgs/msg/VehicleOdometry" || ros2_type == "builtin_interfaces/msg/Time") {
    return nullptr;  // no ROS 1 counterpart (ROS 1 `time` is a primitive)
  }
  for (const Entry& e : kTable) {
    if (ros2_type == e.ros2_type) return e.fn;
  }
  return nullptr;
}

}  // namespace

bool is_ros1_transcodable(std::string_view ros1_type) {
  const auto ros2 = ros1_to_ros2_type(ros1_type);
  return ros2 && find_transcoder(*ros2) != nullptr;
}

TranscodeResult transcode_ros1_to_cdr(std::string_view ros1_type,
                                      std::span<const uint8_t> ros1_bytes, Endian endian) {
  const auto ros2 = ros1_to_ros2_type(ros1_type);
  const TranscodeFn fn = ros2 ? find_transcoder(*ros2) : nullptr;
  if (fn == nullptr) {
    TranscodeResult out;
    out.status.error = DecodeError::kUnsupportedType;
    out.status.field = std::string(ros1_type);
    out.status.problem = "no ROS 1 -> CDR transcoder for '" + std::string(ros1_type) + "'";
    return out;
  }
  return fn(ros1_bytes, endian);
}

}  // namespace frlio::io::codec
