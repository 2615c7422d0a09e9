// libFuzzer target: CDR decoders of every message type. The first byte picks the type; the rest
// is the serialized message. Property: decode never crashes; a decoded message re-encodes to
// bytes that decode and re-encode to themselves.
#include <cstddef>
#include <cstdint>
#include <span>
#include <tuple>

#include "io/codec/cdr.hpp"

namespace {

using namespace frlio::io;

template <class T>
void check(std::span<const uint8_t> bytes) {
  T m{};
  const codec::DecodeResult r = codec::decode_cdr(bytes, m);
  if (!r.ok() && r.error != codec::DecodeError::kInconsistent) return;
  const auto once =
      codec::encode_cdr(m, bytes[1] == 0 ? codec::Endian::kBig : codec::Endian::kLittle);
  T again{};
  const codec::DecodeResult r2 = codec::decode_cdr(once, again);
  if (!r2.ok() && r2.error != codec::DecodeError::kInconsistent) __builtin_trap();
  const auto twice =
      codec::encode_cdr(again, bytes[1] == 0 ? codec::Endian::kBig : codec::Endian::kLittle);
  if (once != twice) __builtin_trap();
}

using Types = std::tuple<msg::Header, msg::Imu, msg::PointCloud2, msg::CustomMsg, msg::Odometry,
                         msg::Path, msg::TFMessage, msg::DiagnosticArray, msg::VehicleOdometry,
                         msg::PoseStamped, msg::TransformStamped, msg::PointField>;

template <std::size_t... I>
void dispatch(uint8_t which, std::span<const uint8_t> bytes, std::index_sequence<I...>) {
  ((which % sizeof...(I) == I ? check<std::tuple_element_t<I, Types>>(bytes) : void()), ...);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  dispatch(data[0], std::span<const uint8_t>(data + 1, size - 1),
           std::make_index_sequence<std::tuple_size_v<Types>>{});
  return 0;
}
