// CDR (XCDR1) encode/decode of every io::msg struct, byte-exact with ROS 2 RMWs and rosbag2.
//
//   std::vector<uint8_t> b = encode_cdr(imu);                 // 00 01 00 00 + payload
//   msg::Imu out; DecodeResult r = decode_cdr(b, out);        // r.ok() or r.message()
//
// Bytes include the 4-byte encapsulation header (as in rosbag2 and DDS serialized payloads).
// Decoding is bounds-checked and allocation-bounded; up to 3 trailing bytes (DDS padding) are
// accepted. CustomMsg and PointCloud2 are also checked for consistency (kInconsistent: the
// message is fully decoded, the caller decides; see check_consistency).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "io/codec/decode_result.hpp"
#include "io/codec/message_types.hpp"
#include "io/codec/wire_stream.hpp"

namespace frlio::io::codec {

/// Serializes `m` as XCDR1 into `out` (cleared first; capacity is reused).
template <CodecMessage T>
void encode_cdr(const T& m, std::vector<uint8_t>& out, Endian endian = Endian::kLittle);

/// Serializes `m` as XCDR1, encapsulation header included.
template <CodecMessage T>
std::vector<uint8_t> encode_cdr(const T& m, Endian endian = Endian::kLittle) {
  std::vector<uint8_t> out;
  encode_cdr(m, out, endian);
  return out;
}

/// Decodes XCDR1 bytes (header included, either endianness) into `out`.
template <CodecMessage T>
DecodeResult decode_cdr(std::span<const uint8_t> bytes, T& out);

/// Semantic checks run by both decoders: CustomMsg point_num == points.size(); PointCloud2
/// row_step >= width * point_step and data.size() == row_step * height. Other types: always ok.
template <CodecMessage T>
DecodeResult check_consistency(const T& m);

}  // namespace frlio::io::codec
