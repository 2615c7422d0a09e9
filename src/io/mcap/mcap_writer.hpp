// Writes one MCAP file (ros2 profile): schemas, channels, chunked or unchunked messages,
// indexes, summary, footer. Hand-written (Debian has no MCAP library), after mcap.dev/spec.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "io/bag/bag_types.hpp"

namespace frlio::io {

/// How an McapWriter lays out its file. Defaults give a fully indexed, CRC-checked file.
struct McapWriteOptions {
  BagCompression compression = BagCompression::kZstd;  ///< chunk compression
  uint64_t chunk_size_bytes = 4 * 1024 * 1024;  ///< uncompressed bytes per chunk; 0 = unchunked
  int compression_level = 1;  ///< zstd level (0 = library default); lz4 acceleration level
  std::string profile = "ros2";
  std::string library = "fr-lio";
  bool chunk_crc = true;              ///< uncompressed CRC in each Chunk (0 when false)
  bool data_crc = true;               ///< DataEnd CRC over the data section
  bool summary_crc = true;            ///< Footer CRC over summary + summary offsets
  bool write_message_indexes = true;  ///< MessageIndex records after each chunk
  bool write_summary = true;          ///< false: no summary, Footer offsets 0 (a streaming file)
  bool write_summary_offsets = true;  ///< SummaryOffset records (only with write_summary)
};

/// Counts a writer has accumulated (for metadata.yaml).
struct McapWriteStats {
  uint64_t message_count = 0;
  int64_t start_time_ns = 0;  ///< earliest log time written (0 if none)
  int64_t end_time_ns = 0;    ///< latest log time written (0 if none)
  std::map<std::string, uint64_t> topic_message_counts;
  uint64_t chunk_count = 0;
  uint64_t bytes_written = 0;  ///< file size so far (complete after close)
};

/// One MCAP file. Not thread-safe. Messages may arrive in any time order (chunks record their
/// min/max log time); readers still return them in log-time order.
class McapWriter {
 public:
  /// Creates (truncates) `path` and writes magic + Header. Throws BagError when it cannot.
  explicit McapWriter(const std::string& path, const McapWriteOptions& options = {});
  /// Closes the file if close() was not called (errors are swallowed here; call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Declares a topic: one Schema per distinct type (encoding ros2msg, data = the full
  /// concatenated definition text) and one Channel (message_encoding = serialization_format,
  /// metadata offered_qos_profiles and, when non-empty, topic_type_hash).
  /// Throws BagError for a duplicate topic name, an empty name/type, or a type re-declared with
  /// a different definition.
  void add_topic(const TopicInfo& topic, const std::string& message_definition);
  /// Appends one serialized message (CDR incl. encapsulation header); publish_time = log_time.
  void write(const std::string& topic, int64_t log_time_ns, std::span<const uint8_t> data);
  /// Appends one message with an explicit publish time. Throws BagError for an undeclared topic,
  /// a negative time, or a write after close().
  void write(const std::string& topic, int64_t log_time_ns, int64_t publish_time_ns,
             std::span<const uint8_t> data);
  /// Adds a Metadata record (rosbag2: name "rosbag2", key "serialized_metadata" = its YAML).
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);
  /// Flushes the open chunk, writes DataEnd, summary, summary offsets, Footer and magic.
  /// Idempotent. Throws BagError on an I/O failure.
  void close();

  [[nodiscard]] const McapWriteStats& stats() const;
  [[nodiscard]] const std::string& path() const;
  [[nodiscard]] bool is_open() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace frlio::io
