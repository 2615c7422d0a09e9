// libFuzzer target: ROS 1 decoders and ROS 1 -> CDR transcoding. The first byte picks the type.
// Property: never crashes; a decoded message re-encodes to exactly the input bytes (ROS 1 has no
// padding or alternative encodings; not for bools (any non-zero octet is true) or nested
// headers (their seq is dropped)); transcoding agrees with
// decode + encode_cdr.
#include <cstddef>
#include <cstdint>
#include <span>

#include "io/codec/cdr.hpp"
#include "io/codec/ros1.hpp"

namespace {

using namespace frlio::io;

template <class T>
void check(std::span<const uint8_t> bytes, const char* ros1_type, bool exact) {
  T m{};
  uint32_t seq = 0;
  const codec::DecodeResult r = codec::decode_ros1(bytes, m, &seq);
  const codec::TranscodeResult t = codec::transcode_ros1_to_cdr(ros1_type, bytes);
  if (t.status.error != r.error) __builtin_trap();
  if (!r.ok() && r.error != codec::DecodeError::kInconsistent) return;
  if (t.cdr != codec::encode_cdr(m)) __builtin_trap();
  const auto re = codec::encode_ros1(m, seq);
  if (exact && !std::equal(re.begin(), re.end(), bytes.begin(), bytes.end())) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::span<const uint8_t> bytes(data + 1, size - 1);
  switch (data[0] % 6) {
    case 0:
      check<msg::Imu>(bytes, "sensor_msgs/Imu", true);
      break;
    case 1:
      check<msg::PointCloud2>(bytes, "sensor_msgs/PointCloud2", false);
      break;
    case 2:
      check<msg::CustomMsg>(bytes, "livox_ros_driver/CustomMsg", true);
      break;
    case 3:
      check<msg::PoseStamped>(bytes, "geometry_msgs/PoseStamped", true);
      break;
    case 4:
      check<msg::Odometry>(bytes, "nav_msgs/Odometry", true);
      break;
    default:
      check<msg::TFMessage>(bytes, "tf2_msgs/TFMessage", false);
      break;
  }
  return 0;
}
