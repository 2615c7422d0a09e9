// Linear scanner for ROS 1 bag v2.0 files, our own code: librosbag needs the index at the end of
// the file and cannot re-index, so a bag cut by power loss (no connection/chunk-info records at
// the end, last chunk cut) is unreadable through it. Like `rosbag reindex`, this walks the records
// from the file header: connection records and chunks (none, bz2 via libbz2, lz4 via liblz4's
// frame format, which is what roslz4 writes), decompressing each chunk with a bounded output, and
// lists every message data record it finds. It stops at the first truncated or corrupt record
// with an issue naming the file, the byte offset and the problem, and keeps everything before it.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "io/bag/bag_types.hpp"

namespace frlio::io::rosbag2 {

struct Ros1ScanLimits {
  /// Largest chunk (uncompressed `size` field) accepted; larger claims are refused as absurd.
  /// rosbag's default chunk is 768 KiB; a chunk grows past that only for one huge message.
  uint64_t max_chunk_bytes = uint64_t{512} << 20;
};

enum class Ros1Compression { kNone, kBz2, kLz4 };

/// One chunk record; `data_len` is what the file holds (less than the record claims when cut).
struct Ros1Chunk {
  uint64_t record_offset = 0;
  uint64_t data_offset = 0;
  uint64_t data_len = 0;
  uint64_t size = 0;  ///< uncompressed size from the chunk header
  Ros1Compression compression = Ros1Compression::kNone;
  bool cut = false;  ///< the file ends inside this chunk: decompress what is there
};

struct Ros1Connection {
  uint32_t id = 0;
  std::string topic;
  std::string type;
  std::string md5sum;
  std::string definition;
};

/// A message data record inside a decompressed chunk.
struct Ros1MessageEntry {
  int64_t time_ns = 0;
  uint32_t chunk = 0;        ///< index into Ros1Scan::chunks
  uint32_t data_offset = 0;  ///< start of the message bytes inside the decompressed chunk
  uint32_t data_len = 0;
};

struct Ros1Scan {
  std::map<uint32_t, Ros1Connection> connections;  ///< by connection id
  /// Messages per connection id, in file order.
  std::map<uint32_t, std::vector<Ros1MessageEntry>> messages;
  std::vector<Ros1Chunk> chunks;
  std::vector<BagIssue> issues;
  /// The walk stopped at a truncated or corrupt record (the last issue says where).
  bool stopped_early = false;
};

/// Walks `file` (the whole bag) record by record. Never throws on bad input: problems become
/// issues with `name` as the file. Bytes before the magic line must be "#ROSBAG V2.0\n".
Ros1Scan scan_ros1_bag(std::span<const uint8_t> file, const std::string& name,
                       const Ros1ScanLimits& limits = {});

struct Ros1ChunkBytes {
  std::span<const uint8_t> bytes;  ///< the decompressed chunk (or its readable prefix)
  std::string problem;             ///< empty when complete and exactly `size` bytes long
};

/// The contents of `chunk`: a view into `file` for uncompressed chunks, else decompressed into
/// `scratch` (never more than chunk.size bytes). A cut chunk yields the prefix its data decodes to.
Ros1ChunkBytes read_ros1_chunk(std::span<const uint8_t> file, const Ros1Chunk& chunk,
                               std::vector<uint8_t>& scratch);

}  // namespace frlio::io::rosbag2
