// libFuzzer: metadata.yaml parser (never throws, bounded) and emit->parse stability.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/rosbag2/bag_metadata.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const frlio::io::rosbag2::MetadataParseResult r = frlio::io::rosbag2::parse_metadata_yaml(text);
  if (r.ok) {
    // Whatever we parsed must survive our own emitter and parse again.
    frlio::io::rosbag2::BagMetadata m = r.metadata;
    if (m.version < 5 || m.version > 9) m.version = 9;
    const auto again =
        frlio::io::rosbag2::parse_metadata_yaml(frlio::io::rosbag2::emit_metadata_yaml(m));
    if (!again.ok || again.metadata.topics.size() != m.topics.size()) __builtin_trap();
  }
  return 0;
}
