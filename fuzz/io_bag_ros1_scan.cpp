// libFuzzer: the ROS 1 linear scanner (fallback for unindexed/cut bags) on arbitrary bytes:
// scan, chunk decompression (none/bz2/lz4 frame), the librosbag-compatible merge, filter and
// seek. Inputs without the "#ROSBAG V2.0\n" line get it prepended so every input is a bag body.
// Property: no crash, no sanitizer report, every problem is a BagError or a BagIssue, yielded
// views lie inside the reader's buffers and come in time order.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "io/rosbag2/ros1_linear_reader.hpp"
#include "io/rosbag2/ros1_scan.hpp"

namespace {

using namespace frlio::io;
using namespace frlio::io::rosbag2;

void read_some(BagReader& reader, int limit) {
  BagMessageView m;
  int64_t last = INT64_MIN;
  for (int i = 0; i < limit && reader.next(m); ++i) {
    if (m.topic == nullptr || m.log_time_ns < last) __builtin_trap();
    if (!m.data.empty()) {
      volatile uint8_t touch = m.data.front() ^ m.data.back();  // ASan checks the span
      (void)touch;
    }
    last = m.log_time_ns;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static constexpr char kMagic[] = "#ROSBAG V2.0\n";
  constexpr size_t kMagicLen = sizeof kMagic - 1;
  std::vector<uint8_t> bag;
  if (size < kMagicLen || std::memcmp(data, kMagic, kMagicLen) != 0) {
    bag.assign(kMagic, kMagic + kMagicLen);
  }
  bag.insert(bag.end(), data, data + size);
  Ros1ScanLimits limits;
  limits.max_chunk_bytes = 8u << 20;  // keep a single input's memory small
  const Ros1Scan scan = scan_ros1_bag(bag, "fuzz.bag", limits);
  std::vector<uint8_t> scratch;
  for (const Ros1Chunk& c : scan.chunks) {
    const Ros1ChunkBytes bytes = read_ros1_chunk(bag, c, scratch);
    if (bytes.bytes.size() > c.size) __builtin_trap();
  }
  try {
    auto reader = Ros1LinearReader::over_bytes("fuzz.bag", bag, limits);
    read_some(*reader, 10000);
    if (!reader->topics().empty()) reader->set_topic_filter({reader->topics().front().name});
    read_some(*reader, 100);
    reader->seek((reader->start_time_ns() + reader->end_time_ns()) / 2);
    read_some(*reader, 100);
    (void)reader->message_definition("std_msgs/String");
  } catch (const BagError&) {
    // nothing readable: expected for most inputs
  }
  return 0;
}
