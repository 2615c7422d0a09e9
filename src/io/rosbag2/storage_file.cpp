// Storage-file factory: sqlite3 (ours), MCAP (frlio_io_mcap), ROS 1 (librosbag).
#include "io/rosbag2/storage_file.hpp"

#include "io/rosbag2/ros1_reader.hpp"
#include "io/rosbag2/sqlite3_storage.hpp"

#ifndef FRLIO_BAG_NO_MCAP
#include "io/mcap/mcap_reader.hpp"
#include "io/mcap/mcap_writer.hpp"
#endif

namespace frlio::io::rosbag2 {
namespace {

class Sqlite3FileWriter final : public StorageFileWriter {
 public:
  Sqlite3FileWriter(const std::string& path, RosDistro distro) : writer_(path, distro) {}
  void add_topic(const TopicInfo& topic, const std::string& definition) override {
    writer_.add_topic(topic, definition);
  }
  void write(const std::string& topic, int64_t t_ns, std::span<const uint8_t> data) override {
    writer_.write(topic, t_ns, data);
  }
  void finish(const std::string& yaml, int version) override { writer_.close(yaml, version); }

 private:
  Sqlite3Writer writer_;
};

#ifndef FRLIO_BAG_NO_MCAP
McapWriteOptions mcap_options(const BagWriteOptions& options) {
  McapWriteOptions o;
  o.compression = options.compression;
  o.chunk_size_bytes = options.chunk_size_bytes;
  return o;
}

class McapFileWriter final : public StorageFileWriter {
 public:
  McapFileWriter(const std::string& path, const BagWriteOptions& options)
      : writer_(path, mcap_options(options)) {}
  void add_topic(const TopicInfo& topic, const std::string& definition) override {
    writer_.add_topic(topic, definition);
  }
  void write(const std::string& topic, int64_t t_ns, std::span<const uint8_t> data) override {
    writer_.write(topic, t_ns, data);
  }
  void finish(const std::string& yaml, int /*version*/) override {
    // rosbag2's MCAP plugin stores the bag metadata as Metadata "rosbag2".
    writer_.add_metadata("rosbag2", {{"serialized_metadata", yaml}});
    writer_.close();
  }

 private:
  McapWriter writer_;
};
#endif

}  // namespace

std::unique_ptr<BagReader> open_storage_file(const std::string& path, BagPathKind kind) {
  switch (kind) {
    case BagPathKind::kSqlite3:
      return Sqlite3Reader::open(path);
    case BagPathKind::kRos1:
      return Ros1Reader::open(path);
    case BagPathKind::kMcap:
#ifndef FRLIO_BAG_NO_MCAP
      return McapReader::open(path);
#else
      throw BagError(path + ": MCAP support is not built (frlio_io_mcap missing)");
#endif
    default:
      break;
  }
  throw BagError(path + ": not a bag file (" + kind_name(kind) + ")");
}

std::unique_ptr<StorageFileWriter> create_storage_file(const std::string& path,
                                                       const BagWriteOptions& options) {
  switch (options.format) {
    case BagFormat::kSqlite3:
      return std::make_unique<Sqlite3FileWriter>(path, options.distro);
    case BagFormat::kMcap:
#ifndef FRLIO_BAG_NO_MCAP
      return std::make_unique<McapFileWriter>(path, options);
#else
      throw BagError(path + ": MCAP support is not built (frlio_io_mcap missing)");
#endif
    case BagFormat::kRos1:
      break;
  }
  throw BagError(path + ": ROS 1 bags cannot be written");
}

const char* storage_extension(BagFormat format) {
  return format == BagFormat::kSqlite3 ? ".db3" : format == BagFormat::kMcap ? ".mcap" : ".bag";
}

const char* storage_identifier(BagFormat format) {
  return format == BagFormat::kSqlite3 ? "sqlite3" : format == BagFormat::kMcap ? "mcap" : "ros1";
}

}  // namespace frlio::io::rosbag2
