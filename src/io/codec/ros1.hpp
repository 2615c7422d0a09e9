// ROS 1 serialization of io::msg structs (decode and encode) and ROS 1 -> CDR transcoding.
//
// ROS 1 wire format: little-endian, packed (no padding), string = u32 length + bytes (no NUL),
// fixed arrays without prefix, variable arrays with a u32 count, Header = u32 seq, u32 sec,
// u32 nsec, string frame_id. io::msg::Header has no seq: decode reports the outermost one,
// encode writes `header_seq` there and 0 in nested headers.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/codec/decode_result.hpp"
#include "io/codec/message_types.hpp"
#include "io/codec/wire_stream.hpp"

namespace frlio::io::codec {

/// Serializes `m` in ROS 1 format into `out` (cleared first).
template <CodecMessage T>
void encode_ros1(const T& m, std::vector<uint8_t>& out, uint32_t header_seq = 0);

template <CodecMessage T>
std::vector<uint8_t> encode_ros1(const T& m, uint32_t header_seq = 0) {
  std::vector<uint8_t> out;
  encode_ros1(m, out, header_seq);
  return out;
}

/// Decodes ROS 1 bytes into `out`. Every byte must be consumed (ROS 1 has no padding).
/// `header_seq` (optional) receives the outermost Header's seq.
template <CodecMessage T>
DecodeResult decode_ros1(std::span<const uint8_t> bytes, T& out, uint32_t* header_seq = nullptr);

/// Result of transcode_ros1_to_cdr. status kInconsistent still carries `cdr` (the message decoded
/// fully; e.g. CustomMsg point_num disagrees with its points) so the caller can count and keep it.
struct TranscodeResult {
  DecodeResult status;
  std::string ros2_type;     ///< e.g. "sensor_msgs/msg/Imu" ("" if unsupported)
  std::vector<uint8_t> cdr;  ///< XCDR1 with encapsulation header; empty on hard errors
};

/// True if `ros1_type` (e.g. "sensor_msgs/Imu", "livox_ros_driver/CustomMsg") can be transcoded.
bool is_ros1_transcodable(std::string_view ros1_type);

/// Decodes ROS 1 bytes of `ros1_type` and re-encodes them as CDR. Supported: sensor_msgs/Imu,
/// sensor_msgs/PointCloud2, sensor_msgs/PointField, livox_ros_driver{,2}/CustomMsg,
/// geometry_msgs/{PoseStamped,TransformStamped,...}, nav_msgs/{Odometry,Path},
/// tf2_msgs/TFMessage (and tf/tfMessage), diagnostic_msgs/DiagnosticArray, std_msgs/Header.
/// Anything else: status kUnsupportedType naming the type.
TranscodeResult transcode_ros1_to_cdr(std::string_view ros1_type,
                                      std::span<const uint8_t> ros1_bytes,
                                      Endian endian = Endian::kLittle);

}  // namespace frlio::io::codec
