// YAML-like text of a decoded message, as `ros2 topic echo` prints it (nested maps, sequences as
// "- " items, numeric arrays inline). Long arrays are cut after `max_array_elements`.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "dds/sample_checks.hpp"
#include "io/codec/message_types.hpp"

namespace frlio::dds {

/// YAML text of `m` (no trailing "---").
template <io::codec::CodecMessage T>
std::string to_yaml(const T& m, std::size_t max_array_elements = 32);

struct EchoResult {
  SampleCheck check;  ///< not ok: `text` is empty and check says why
  std::string text;
};

/// Decodes `cdr` as `ros_type` (one of supported_ros_types()) with the checks of
/// sample_checks.hpp and formats it. An unsupported type gives a kDecode check naming it.
EchoResult cdr_to_yaml(std::string_view ros_type, std::span<const uint8_t> cdr,
                       std::size_t max_array_elements = 32);

}  // namespace frlio::dds
