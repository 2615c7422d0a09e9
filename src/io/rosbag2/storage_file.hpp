// One storage file (a .db3 or .mcap) behind the bag directory: open for reading, create for
// writing.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/rosbag2/format_detect.hpp"

namespace frlio::io::rosbag2 {

/// Writes the messages of one storage file; the directory writer keeps the statistics.
class StorageFileWriter {
 public:
  virtual ~StorageFileWriter() = default;
  virtual void add_topic(const TopicInfo& topic, const std::string& message_definition) = 0;
  virtual void write(const std::string& topic, int64_t log_time_ns,
                     std::span<const uint8_t> data) = 0;
  /// Stores the bag metadata inside the file (sqlite3 `metadata` table, MCAP `rosbag2`
  /// Metadata record) and closes it.
  virtual void finish(const std::string& metadata_yaml, int metadata_version) = 0;
};

/// Opens one file of a known kind (kSqlite3, kMcap, kRos1). Throws BagError.
std::unique_ptr<BagReader> open_storage_file(const std::string& path, BagPathKind kind);

/// Creates one storage file for `options.format`. Throws BagError.
std::unique_ptr<StorageFileWriter> create_storage_file(const std::string& path,
                                                       const BagWriteOptions& options);

/// File name extension (with dot) for a storage format: ".db3" or ".mcap".
const char* storage_extension(BagFormat format);
/// rosbag2 storage_identifier: "sqlite3" or "mcap".
const char* storage_identifier(BagFormat format);

}  // namespace frlio::io::rosbag2
