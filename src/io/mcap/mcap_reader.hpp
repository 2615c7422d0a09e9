// Reads one MCAP file as a BagReader: indexed (summary + chunk indexes) or by linear scan,
// chunked or not, zstd/lz4/uncompressed, zero-copy. Hand-written (Debian has no MCAP library).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/bag/bag_reader.hpp"

namespace frlio::io {

struct McapReadOptions {
  bool verify_crcs = true;  ///< check non-zero chunk, summary and (linear scan) data CRCs
  bool use_summary = true;  ///< false forces the linear scan even when a summary exists
  /// Largest uncompressed chunk accepted; bigger claims are reported and skipped.
  uint64_t max_chunk_bytes = uint64_t{1} << 30;
  /// Decompressed bytes held at once by chunks that overlap in time. Past it, further chunks
  /// wait until one drains: memory stays bounded and an issue reports that log-time order may be
  /// broken there.
  uint64_t max_active_bytes = uint64_t{1} << 30;
  size_t max_issues = 256;  ///< issues kept; later ones are counted in one final issue
};

/// A Metadata record (rosbag2 writes name "rosbag2", key "serialized_metadata").
struct McapMetadata {
  std::string name;
  std::vector<std::pair<std::string, std::string>> entries;
};

/// Log-time ordered reader of one .mcap file. Damage (truncation, bad lengths, CRC mismatches,
/// corrupt compression) becomes a BagIssue naming file, offset and problem; everything still
/// readable is returned. A chunk whose CRC does not match is skipped whole.
class McapReader final : public BagReader {
 public:
  /// Maps `path`. Throws BagError when it cannot be opened or does not start like an MCAP file
  /// (a file cut inside the magic opens with an issue instead).
  static std::unique_ptr<McapReader> open(const std::string& path,
                                          const McapReadOptions& options = {});
  /// Reads from memory that must outlive the reader; `name` is used in issues.
  static std::unique_ptr<McapReader> open_memory(std::span<const uint8_t> bytes,
                                                 const std::string& name,
                                                 const McapReadOptions& options = {});
  ~McapReader() override;
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  [[nodiscard]] BagFormat format() const override { return BagFormat::kMcap; }
  [[nodiscard]] const std::vector<TopicInfo>& topics() const override;
  [[nodiscard]] int64_t start_time_ns() const override;
  [[nodiscard]] int64_t end_time_ns() const override;
  [[nodiscard]] std::string message_definition(const std::string& type) const override;
  void set_topic_filter(const std::vector<std::string>& topics) override;
  void seek(int64_t t_ns) override;
  bool next(BagMessageView& out) override;
  [[nodiscard]] const std::vector<BagIssue>& issues() const override;

  [[nodiscard]] const std::string& profile() const;
  [[nodiscard]] const std::string& library() const;
  [[nodiscard]] const std::vector<McapMetadata>& metadata() const;
  /// True when the summary's chunk indexes drive reading (false: linear scan of the file).
  [[nodiscard]] bool indexed() const;
  [[nodiscard]] size_t chunk_count() const;

 private:
  struct Impl;
  explicit McapReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace frlio::io
