// rosbag2 sqlite3 storage: schema detection, streaming ordered reads, rosbag2-identical writes.
#include "io/rosbag2/sqlite3_storage.hpp"

#include <sqlite3.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <set>

namespace frlio::io::rosbag2 {
namespace {

/// Owns a prepared statement for the duration of one query at open time.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      const std::string msg = sqlite3_errmsg(db);
      sqlite3_finalize(stmt_);
      throw BagError(path + ": sqlite3: " + msg + " (in '" + sql + "')");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  /// SQLITE_ROW / SQLITE_DONE, throws on anything else.
  bool step(sqlite3* db, const std::string& path) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw BagError(path + ": sqlite3: " + sqlite3_errmsg(db));
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

std::string column_text(sqlite3_stmt* stmt, int col) {
  const unsigned char* text = sqlite3_column_text(stmt, col);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<size_t>(sqlite3_column_bytes(stmt, col)))
              : std::string();
}

bool has_table(sqlite3* db, const std::string& path, const std::string& name) {
  Statement s(db, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?1", path);
  sqlite3_bind_text(s.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
  return s.step(db, path);
}

std::set<std::string> table_columns(sqlite3* db, const std::string& path,
                                    const std::string& table) {
  Statement s(db, "PRAGMA table_info(" + table + ")", path);
  std::set<std::string> columns;
  while (s.step(db, path)) columns.insert(column_text(s.get(), 1));
  return columns;
}

constexpr uint64_t kBatchBytes = 64u << 20;
constexpr uint64_t kBatchMessages = 20000;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Reader

Sqlite3Reader::Sqlite3Reader(std::string path) : path_(std::move(path)) {}

Sqlite3Reader::~Sqlite3Reader() {
  sqlite3_finalize(iter_);
  sqlite3_close(db_);
}

std::unique_ptr<Sqlite3Reader> Sqlite3Reader::open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw BagError(path + ": not a regular file");
  }
  std::unique_ptr<Sqlite3Reader> reader(new Sqlite3Reader(path));
  reader->load();
  return reader;
}

void Sqlite3Reader::load() {
  // Read-only and immutable-agnostic: a bag on a read-only medium opens too.
  if (sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) !=
      SQLITE_OK) {
    throw BagError(path_ +
                   ": sqlite3 cannot open: " + (db_ ? sqlite3_errmsg(db_) : "out of memory"));
  }
  // A truncated file (recording cut by power loss) has a header claiming more pages than the
  // file holds; sqlite then refuses even the schema unless writable_schema is set, which on a
  // read-only connection only makes it use the pages that exist. Report the truncation.
  check_truncation();
  sqlite3_exec(db_, "PRAGMA writable_schema=ON;", nullptr, nullptr, nullptr);
  if (!has_table(db_, path_, "topics") || !has_table(db_, path_, "messages")) {
    throw BagError(path_ + ": not a rosbag2 sqlite3 bag (no 'topics'/'messages' table)");
  }
  if (has_table(db_, path_, "schema")) {
    Statement s(db_, "SELECT schema_version, ros_distro FROM schema ORDER BY schema_version DESC",
                path_);
    if (s.step(db_, path_)) {
      schema_version_ = sqlite3_column_int(s.get(), 0);
      ros_distro_ = column_text(s.get(), 1);
    }
  }
  if (has_table(db_, path_, "metadata")) {
    try {
      Statement s(db_, "SELECT metadata FROM metadata ORDER BY id DESC LIMIT 1", path_);
      if (s.step(db_, path_)) stored_metadata_ = column_text(s.get(), 0);
    } catch (const BagError& e) {
      log_.add(path_, 0, "", std::string("metadata table unreadable: ") + e.what());
    }
  }

  const std::set<std::string> columns = table_columns(db_, path_, "topics");
  for (const char* needed : {"id", "name", "type", "serialization_format"}) {
    if (!columns.count(needed)) {
      throw BagError(path_ + ": topics table lacks column '" + needed + "'");
    }
  }
  const bool has_qos = columns.count("offered_qos_profiles") > 0;
  const bool has_hash = columns.count("type_description_hash") > 0;
  {
    const std::string sql = std::string("SELECT id, name, type, serialization_format, ") +
                            (has_qos ? "offered_qos_profiles" : "''") + ", " +
                            (has_hash ? "type_description_hash" : "''") +
                            " FROM topics ORDER BY id";
    Statement s(db_, sql, path_);
    while (s.step(db_, path_)) {
      TopicInfo topic;
      const int64_t id = sqlite3_column_int64(s.get(), 0);
      topic.name = column_text(s.get(), 1);
      topic.type = column_text(s.get(), 2);
      topic.serialization_format = column_text(s.get(), 3);
      topic.offered_qos_profiles = column_text(s.get(), 4);
      topic.type_description_hash = column_text(s.get(), 5);
      if (topic_index_by_id_.count(id)) {
        log_.add(path_, 0, topic.name, "duplicate topic id " + std::to_string(id));
        continue;
      }
      topic_index_by_id_[id] = topics_.size();
      topics_.push_back(std::move(topic));
    }
  }
  if (has_table(db_, path_, "message_definitions")) {
    try {
      Statement s(db_, "SELECT topic_type, encoded_message_definition FROM message_definitions",
                  path_);
      while (s.step(db_, path_)) definitions_[column_text(s.get(), 0)] = column_text(s.get(), 1);
    } catch (const BagError& e) {
      log_.add(path_, 0, "", std::string("message_definitions unreadable: ") + e.what());
    }
  }

  // Counts and time range. The scan touches only the row headers (the blob overflow pages are
  // not read because `data` is not requested).
  try {
    Statement s(db_,
                "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages "
                "GROUP BY topic_id",
                path_);
    bool any = false;
    while (s.step(db_, path_)) {
      const int64_t id = sqlite3_column_int64(s.get(), 0);
      const auto count = static_cast<uint64_t>(sqlite3_column_int64(s.get(), 1));
      const int64_t lo = sqlite3_column_int64(s.get(), 2);
      const int64_t hi = sqlite3_column_int64(s.get(), 3);
      const auto it = topic_index_by_id_.find(id);
      if (it == topic_index_by_id_.end()) {
        log_.add(path_, 0, "",
                 std::to_string(count) + " messages reference unknown topic id " +
                     std::to_string(id) + "; they are skipped");
        continue;
      }
      topics_[it->second].message_count = count;
      start_ns_ = any ? std::min(start_ns_, lo) : lo;
      end_ns_ = any ? std::max(end_ns_, hi) : hi;
      any = true;
    }
  } catch (const BagError& e) {
    log_.add(path_, 0, "", std::string("cannot count messages: ") + e.what());
  }
  prepare_iteration();
}

void Sqlite3Reader::check_truncation() {
  std::ifstream in(path_, std::ios::binary);
  std::array<uint8_t, 100> header{};
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  if (in.gcount() < static_cast<std::streamsize>(header.size())) {
    throw BagError(path_ + ": shorter than the 100-byte sqlite3 header");
  }
  const uint32_t page_size_field = (uint32_t{header[16]} << 8) | header[17];
  const uint64_t page_size = page_size_field == 1 ? 65536 : page_size_field;
  const uint64_t pages = (uint64_t{header[28]} << 24) | (uint64_t{header[29]} << 16) |
                         (uint64_t{header[30]} << 8) | header[31];
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path_, ec);
  if (!ec && pages > 0 && page_size * pages > size) {
    log_.add(path_, size, "",
             "file is truncated: the sqlite3 header describes " +
                 std::to_string(page_size * pages) + " bytes but the file has " +
                 std::to_string(size) + "; reading what remains");
  }
}

std::string Sqlite3Reader::message_definition(const std::string& type) const {
  const auto it = definitions_.find(type);
  return it == definitions_.end() ? std::string() : it->second;
}

void Sqlite3Reader::set_topic_filter(const std::vector<std::string>& topics) {
  filter_ids_.clear();
  filter_active_ = !topics.empty();
  for (const auto& [id, index] : topic_index_by_id_) {
    for (const std::string& name : topics) {
      if (topics_[index].name == name) filter_ids_.push_back(id);
    }
  }
  seek_ns_ = INT64_MIN;
  prepare_iteration();
}

void Sqlite3Reader::seek(int64_t t_ns) {
  seek_ns_ = t_ns;
  prepare_iteration();
}

void Sqlite3Reader::prepare_iteration() {
  sqlite3_finalize(iter_);
  iter_ = nullptr;
  failed_ = false;
  // ORDER BY timestamp, id is satisfied by timestamp_idx (index entries carry the rowid), so
  // sqlite streams rows without a sort; ties keep insertion order.
  std::string sql = "SELECT timestamp, topic_id, data FROM messages WHERE timestamp >= ?1";
  if (filter_active_) {
    sql += " AND topic_id IN (";
    for (size_t i = 0; i < filter_ids_.size(); ++i) {
      if (i > 0) sql += ',';
      sql += std::to_string(filter_ids_[i]);
    }
    sql += filter_ids_.empty() ? "NULL)" : ")";
  }
  sql += " ORDER BY timestamp, id";
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &iter_, nullptr) != SQLITE_OK) {
    log_.add(path_, 0, "", std::string("cannot query messages: ") + sqlite3_errmsg(db_));
    sqlite3_finalize(iter_);
    iter_ = nullptr;
    failed_ = true;
    return;
  }
  sqlite3_bind_int64(iter_, 1, seek_ns_);
}

bool Sqlite3Reader::next(BagMessageView& out) {
  while (!failed_ && iter_) {
    const int rc = sqlite3_step(iter_);
    if (rc == SQLITE_DONE) return false;
    if (rc != SQLITE_ROW) {
      // Corruption (truncated file, bad page): report and stop; what came before was delivered.
      log_.add(path_, 0, "",
               std::string("sqlite3 error while reading messages: ") + sqlite3_errmsg(db_) +
                   "; reading stops here");
      failed_ = true;
      return false;
    }
    const int64_t topic_id = sqlite3_column_int64(iter_, 1);
    const auto it = topic_index_by_id_.find(topic_id);
    if (it == topic_index_by_id_.end()) continue;  // counted as an issue at open
    const TopicInfo& topic = topics_[it->second];
    const void* blob = sqlite3_column_blob(iter_, 2);
    const int size = sqlite3_column_bytes(iter_, 2);
    if (topic.serialization_format == "cdr" && size < 4) {
      log_.add(path_, 0, topic.name,
               "message at t=" + std::to_string(sqlite3_column_int64(iter_, 0)) + " has " +
                   std::to_string(size) + " bytes, shorter than the 4-byte CDR header; skipped");
      continue;
    }
    out.topic = &topic;
    out.log_time_ns = sqlite3_column_int64(iter_, 0);
    out.publish_time_ns = out.log_time_ns;
    out.data =
        std::span<const uint8_t>(static_cast<const uint8_t*>(blob), static_cast<size_t>(size));
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Writer

Sqlite3Writer::Sqlite3Writer(const std::string& path, RosDistro distro)
    : path_(path), distro_(distro) {
  std::error_code ec;
  if (std::filesystem::exists(path_, ec)) throw BagError(path_ + ": already exists");
  if (sqlite3_open_v2(path_.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path_ + ": sqlite3 cannot create: " + msg);
  }
  try {
    exec("PRAGMA journal_mode=MEMORY;");
    exec("PRAGMA synchronous=OFF;");
    // Table text as rosbag2 creates it (sqlite_master keeps it verbatim).
    exec("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);");
    exec(
        "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
        "metadata TEXT NOT NULL);");
    if (distro_ == RosDistro::kHumble) {
      exec(
          "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
          "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);");
      exec("INSERT INTO schema (schema_version, ros_distro) VALUES (3, 'humble');");
    } else {
      exec(
          "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
          "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,"
          "type_description_hash TEXT NOT NULL);");
      exec(
          "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,"
          "encoding TEXT NOT NULL,encoded_message_definition TEXT NOT NULL,"
          "type_description_hash TEXT NOT NULL);");
      exec("INSERT INTO schema (schema_version, ros_distro) VALUES (4, 'jazzy');");
    }
    exec(
        "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
        "timestamp INTEGER NOT NULL, data BLOB NOT NULL);");
    exec("CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    const char* sql = "INSERT INTO messages (timestamp, topic_id, data) VALUES (?1, ?2, ?3)";
    if (sqlite3_prepare_v2(db_, sql, -1, &insert_message_, nullptr) != SQLITE_OK) {
      throw BagError(path_ + ": sqlite3: " + sqlite3_errmsg(db_));
    }
    exec("BEGIN TRANSACTION;");
  } catch (...) {
    sqlite3_finalize(insert_message_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Sqlite3Writer::~Sqlite3Writer() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() explicitly to see errors.
  }
}

void Sqlite3Writer::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw BagError(path_ + ": sqlite3: " + msg);
  }
}

void Sqlite3Writer::add_topic(const TopicInfo& topic, const std::string& message_definition) {
  if (closed_) throw BagError(path_ + ": add_topic after close");
  const auto existing = topics_.find(topic.name);
  if (existing != topics_.end()) {
    if (existing->second.type != topic.type) {
      throw BagError(path_ + ": topic " + topic.name + " declared as " + existing->second.type +
                     " and as " + topic.type);
    }
    return;
  }
  const bool jazzy = distro_ == RosDistro::kJazzy;
  const char* sql =
      jazzy ? "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, "
              "type_description_hash) VALUES (?1, ?2, ?3, ?4, ?5)"
            : "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) "
              "VALUES (?1, ?2, ?3, ?4)";
  Statement s(db_, sql, path_);
  sqlite3_bind_text(s.get(), 1, topic.name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 2, topic.type.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 3, topic.serialization_format.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 4, topic.offered_qos_profiles.c_str(), -1, SQLITE_TRANSIENT);
  if (jazzy)
    sqlite3_bind_text(s.get(), 5, topic.type_description_hash.c_str(), -1, SQLITE_TRANSIENT);
  s.step(db_, path_);
  topics_[topic.name] = Topic{sqlite3_last_insert_rowid(db_), topic.type};

  if (jazzy && !defined_types_.count(topic.type)) {
    Statement d(db_,
                "INSERT INTO message_definitions (topic_type, encoding, "
                "encoded_message_definition, type_description_hash) VALUES (?1, ?2, ?3, ?4)",
                path_);
    // rosbag2 records "unknown" with an empty text when it has no definition.
    const char* encoding = message_definition.empty() ? "unknown" : "ros2msg";
    sqlite3_bind_text(d.get(), 1, topic.type.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(d.get(), 2, encoding, -1, SQLITE_STATIC);
    sqlite3_bind_text(d.get(), 3, message_definition.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(d.get(), 4, topic.type_description_hash.c_str(), -1, SQLITE_TRANSIENT);
    d.step(db_, path_);
    defined_types_[topic.type] = true;
  }
}

void Sqlite3Writer::write(const std::string& topic, int64_t log_time_ns,
                          std::span<const uint8_t> data) {
  if (closed_) throw BagError(path_ + ": write after close");
  const auto it = topics_.find(topic);
  if (it == topics_.end()) throw BagError(path_ + ": write to undeclared topic " + topic);
  sqlite3_reset(insert_message_);
  sqlite3_bind_int64(insert_message_, 1, log_time_ns);
  sqlite3_bind_int64(insert_message_, 2, it->second.id);
  // SQLITE_STATIC: the caller's buffer lives until sqlite3_step returns.
  sqlite3_bind_blob64(insert_message_, 3, data.empty() ? "" : static_cast<const void*>(data.data()),
                      data.size(), SQLITE_STATIC);
  if (sqlite3_step(insert_message_) != SQLITE_DONE) {
    throw BagError(path_ + ": sqlite3 insert failed on " + topic + ": " + sqlite3_errmsg(db_));
  }
  sqlite3_clear_bindings(insert_message_);
  ++it->second.count;
  stats_.start_ns = stats_.message_count ? std::min(stats_.start_ns, log_time_ns) : log_time_ns;
  stats_.end_ns = stats_.message_count ? std::max(stats_.end_ns, log_time_ns) : log_time_ns;
  ++stats_.message_count;
  batch_bytes_ += data.size();
  if (++batch_messages_ >= kBatchMessages || batch_bytes_ >= kBatchBytes) commit_batch();
}

void Sqlite3Writer::commit_batch() {
  exec("COMMIT;");
  exec("BEGIN TRANSACTION;");
  batch_bytes_ = 0;
  batch_messages_ = 0;
}

uint64_t Sqlite3Writer::topic_message_count(const std::string& topic) const {
  const auto it = topics_.find(topic);
  return it == topics_.end() ? 0 : it->second.count;
}

void Sqlite3Writer::close(const std::string& metadata_yaml, int metadata_version) {
  if (closed_ || !db_) return;
  closed_ = true;
  sqlite3_finalize(insert_message_);
  insert_message_ = nullptr;
  std::string error;
  try {
    if (!metadata_yaml.empty()) {
      Statement s(db_, "INSERT INTO metadata (metadata_version, metadata) VALUES (?1, ?2)", path_);
      sqlite3_bind_int(s.get(), 1, metadata_version);
      sqlite3_bind_text(s.get(), 2, metadata_yaml.c_str(), -1, SQLITE_TRANSIENT);
      s.step(db_, path_);
    }
    exec("COMMIT;");
  } catch (const BagError& e) {
    error = e.what();
  }
  if (sqlite3_close(db_) != SQLITE_OK && error.empty()) {
    error = path_ + ": sqlite3 close failed: " + sqlite3_errmsg(db_);
  }
  db_ = nullptr;
  if (!error.empty()) throw BagError(error);
}

}  // namespace frlio::io::rosbag2
