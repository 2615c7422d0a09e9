// rosbag2 sqlite3 storage (.db3): reader for schema v3 (Humble), v4 (Jazzy) and older files
// without a `schema` table; writer for v3 and v4. Uses Debian's libsqlite3.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/issue_log.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace frlio::io::rosbag2 {

/// Streams one .db3 file in timestamp order through the `timestamp_idx` index. Message views
/// point at sqlite3_column_blob memory, valid until the next next()/seek()/set_topic_filter().
class Sqlite3Reader final : public BagReader {
 public:
  /// Opens read-only; throws BagError (naming the file) when it is not a readable rosbag2 db3.
  static std::unique_ptr<Sqlite3Reader> open(const std::string& path);
  ~Sqlite3Reader() override;
  Sqlite3Reader(const Sqlite3Reader&) = delete;
  Sqlite3Reader& operator=(const Sqlite3Reader&) = delete;

  [[nodiscard]] BagFormat format() const override { return BagFormat::kSqlite3; }
  [[nodiscard]] const std::vector<TopicInfo>& topics() const override { return topics_; }
  [[nodiscard]] int64_t start_time_ns() const override { return start_ns_; }
  [[nodiscard]] int64_t end_time_ns() const override { return end_ns_; }
  [[nodiscard]] std::string message_definition(const std::string& type) const override;
  void set_topic_filter(const std::vector<std::string>& topics) override;
  void seek(int64_t t_ns) override;
  bool next(BagMessageView& out) override;
  [[nodiscard]] const std::vector<BagIssue>& issues() const override { return log_.issues(); }

  /// 0 when the file has no `schema` table (pre-Humble rosbag2).
  [[nodiscard]] int schema_version() const { return schema_version_; }
  [[nodiscard]] const std::string& ros_distro() const { return ros_distro_; }
  /// YAML stored in the `metadata` table (empty when absent).
  [[nodiscard]] const std::string& stored_metadata_yaml() const { return stored_metadata_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  explicit Sqlite3Reader(std::string path);
  void load();
  void check_truncation();
  void prepare_iteration();

  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* iter_ = nullptr;
  std::vector<TopicInfo> topics_;
  std::map<int64_t, size_t> topic_index_by_id_;
  std::map<std::string, std::string> definitions_;
  std::vector<int64_t> filter_ids_;
  bool filter_active_ = false;
  int64_t seek_ns_ = INT64_MIN;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  int schema_version_ = 0;
  std::string ros_distro_;
  std::string stored_metadata_;
  bool failed_ = false;
  IssueLog log_;
};

/// Per-file statistics a writer collects (for metadata.yaml `files:`).
struct StorageFileStats {
  int64_t start_ns = 0;
  int64_t end_ns = 0;
  uint64_t message_count = 0;
};

/// Writes one .db3 file with rosbag2's exact tables for the distro (v3 Humble, v4 Jazzy).
/// Pragmas as rosbag2's "optimized" preset (journal in memory, no fsync); batched transactions.
class Sqlite3Writer {
 public:
  /// Creates `path` (must not exist). Throws BagError.
  Sqlite3Writer(const std::string& path, RosDistro distro);
  ~Sqlite3Writer();
  Sqlite3Writer(const Sqlite3Writer&) = delete;
  Sqlite3Writer& operator=(const Sqlite3Writer&) = delete;

  /// Declares a topic (Jazzy also records `message_definition` per type). Throws BagError when
  /// the name was declared with another type.
  void add_topic(const TopicInfo& topic, const std::string& message_definition);
  /// Appends a message to a declared topic (BagError otherwise).
  void write(const std::string& topic, int64_t log_time_ns, std::span<const uint8_t> data);
  /// Commits, stores `metadata_yaml` in the `metadata` table (when non-empty) and closes.
  void close(const std::string& metadata_yaml = "", int metadata_version = 0);

  [[nodiscard]] const StorageFileStats& stats() const { return stats_; }
  [[nodiscard]] uint64_t topic_message_count(const std::string& topic) const;

 private:
  void exec(const char* sql);
  void commit_batch();

  std::string path_;
  RosDistro distro_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_message_ = nullptr;
  struct Topic {
    int64_t id;
    std::string type;
    uint64_t count = 0;
  };
  std::map<std::string, Topic> topics_;
  std::map<std::string, bool> defined_types_;
  StorageFileStats stats_;
  uint64_t batch_bytes_ = 0;
  uint64_t batch_messages_ = 0;
  bool closed_ = false;
};

}  // namespace frlio::io::rosbag2
