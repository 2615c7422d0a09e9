// rosbag2 bag directories: reading (metadata optional, split files merged) and writing.
#include "io/rosbag2/bag_directory.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/rosbag2/merge_reader.hpp"
#include "io/rosbag2/storage_file.hpp"

namespace frlio::io::rosbag2 {
namespace fs = std::filesystem;
namespace {

constexpr uintmax_t kMaxMetadataFileBytes = 64u << 20;

/// Split index N of "<name>_N.<ext>" (SIZE_MAX when the name has none).
size_t split_index(const std::string& stem) {
  const size_t us = stem.rfind('_');
  if (us == std::string::npos || us + 1 >= stem.size()) return SIZE_MAX;
  size_t n = 0;
  for (size_t i = us + 1; i < stem.size(); ++i) {
    if (stem[i] < '0' || stem[i] > '9' || n > SIZE_MAX / 20) return SIZE_MAX;
    n = n * 10 + static_cast<size_t>(stem[i] - '0');
  }
  return n;
}

/// Storage files present in `dir` (recognised by magic bytes), in split order.
std::vector<std::string> scan_storage_files(const std::string& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const BagPathKind kind = detect_path(entry.path().string());
    if (kind == BagPathKind::kSqlite3 || kind == BagPathKind::kMcap) found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end(), [](const fs::path& a, const fs::path& b) {
    const size_t ia = split_index(a.stem().string());
    const size_t ib = split_index(b.stem().string());
    return ia != ib ? ia < ib : a.filename() < b.filename();
  });
  std::vector<std::string> names;
  for (const fs::path& p : found) names.push_back(p.filename().string());
  return names;
}

/// A listed path is usable when relative and staying inside the bag directory.
bool is_safe_relative(const std::string& rel) {
  const fs::path p(rel);
  if (rel.empty() || p.is_absolute()) return false;
  for (const auto& part : p) {
    if (part == "..") return false;
  }
  return true;
}

}  // namespace

bool read_metadata_file(const std::string& dir, BagMetadata& out,
                        std::vector<std::string>& problems) {
  const fs::path file = fs::path(dir) / "metadata.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  const uintmax_t size = fs::file_size(file, ec);
  if (ec || size > kMaxMetadataFileBytes) {
    problems.push_back("metadata.yaml is " + std::to_string(size) + " bytes; not read");
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  MetadataParseResult parsed = parse_metadata_yaml(text.str());
  problems.insert(problems.end(), parsed.problems.begin(), parsed.problems.end());
  if (!parsed.ok) return false;
  out = std::move(parsed.metadata);
  return true;
}

std::unique_ptr<BagReader> open_bag_directory(const std::string& dir) {
  std::vector<BagIssue> issues;
  const std::string meta_path = (fs::path(dir) / "metadata.yaml").string();
  BagMetadata meta;
  std::vector<std::string> problems;
  const bool have_meta = read_metadata_file(dir, meta, problems);
  for (const std::string& p : problems) issues.push_back(BagIssue{meta_path, 0, "", p});

  std::vector<std::string> listed;
  if (have_meta) {
    listed = meta.relative_file_paths;
    if (listed.empty()) {
      for (const BagFileInfo& f : meta.files) listed.push_back(f.path);
    }
    if (!meta.compression_format.empty() && meta.compression_mode == "FILE") {
      issues.push_back(BagIssue{meta_path, 0, "",
                                "file-level compression '" + meta.compression_format +
                                    "' is not supported; compressed files are skipped"});
    }
  }
  std::vector<std::string> files;
  for (const std::string& rel : listed) {
    if (!is_safe_relative(rel)) {
      issues.push_back(BagIssue{meta_path, 0, "",
                                "listed file '" + rel + "' is not a path inside the bag; ignored"});
      continue;
    }
    const std::string full = (fs::path(dir) / rel).string();
    if (detect_path(full) == BagPathKind::kMissing) {
      issues.push_back(BagIssue{full, 0, "", "listed in metadata.yaml but missing"});
      continue;
    }
    files.push_back(rel);
  }
  if (files.empty()) {
    // No (usable) metadata: rosbag2 also opens the storage file(s) directly.
    files = scan_storage_files(dir);
    if (have_meta && !files.empty()) {
      issues.push_back(BagIssue{meta_path, 0, "",
                                "no listed storage file is usable; reading the " +
                                    std::to_string(files.size()) + " file(s) found instead"});
    }
  }
  if (files.empty()) {
    throw BagError(dir + ": no storage file (.db3/.mcap) found in the bag directory" +
                   (issues.empty() ? std::string() : " (" + issues.front().problem + ")"));
  }

  std::vector<std::unique_ptr<BagReader>> parts;
  std::vector<std::string> opened;
  std::string first_error;
  for (const std::string& rel : files) {
    const std::string full = (fs::path(dir) / rel).string();
    const BagPathKind kind = detect_path(full);
    try {
      if (kind != BagPathKind::kSqlite3 && kind != BagPathKind::kMcap) {
        throw BagError(full + ": not a sqlite3 or MCAP file (magic bytes)");
      }
      parts.push_back(open_storage_file(full, kind));
      opened.push_back(full);
    } catch (const BagError& e) {
      if (first_error.empty()) first_error = e.what();
      issues.push_back(BagIssue{full, 0, "", e.what()});
    }
  }
  if (parts.empty()) throw BagError(dir + ": no readable storage file: " + first_error);

  auto reader =
      std::make_unique<MergeReader>(std::move(parts), std::move(opened), std::move(issues));
  if (have_meta) {
    uint64_t actual = 0;
    for (const TopicInfo& t : reader->topics()) actual += t.message_count;
    if (actual != meta.message_count) {
      std::vector<BagIssue> extra{
          BagIssue{meta_path, 0, "",
                   "metadata.yaml says " + std::to_string(meta.message_count) +
                       " messages, the storage holds " + std::to_string(actual)}};
      reader->add_issues(std::move(extra));
    }
  }
  return reader;
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

class DirectoryWriter final : public BagWriter {
 public:
  DirectoryWriter(const std::string& dir, const BagWriteOptions& options)
      : dir_(dir), options_(options) {
    std::error_code ec;
    if (fs::exists(dir_, ec)) {
      if (!fs::is_directory(dir_, ec) || !fs::is_empty(dir_, ec)) {
        throw BagError(dir_ + ": exists and is not an empty directory");
      }
    } else if (!fs::create_directories(dir_, ec) || ec) {
      throw BagError(dir_ + ": cannot create directory: " + ec.message());
    }
    if (options_.format == BagFormat::kRos1) throw BagError(dir_ + ": ROS 1 bags are read-only");
    std::string name = fs::path(dir_).lexically_normal().filename().string();
    if (name.empty()) name = fs::path(dir_).lexically_normal().parent_path().filename().string();
    if (name.empty()) name = "bag";
    file_name_ = name + "_0" + storage_extension(options_.format);
    storage_ = create_storage_file((fs::path(dir_) / file_name_).string(), options_);
  }
  ~DirectoryWriter() override {
    try {
      close();
    } catch (const std::exception&) {
      // destructors cannot report; call close() to see errors
    }
  }

  void add_topic(const TopicInfo& topic, const std::string& message_definition) override {
    if (closed_) throw BagError(dir_ + ": add_topic after close");
    if (index_.count(topic.name)) {
      if (topics_[index_[topic.name]].type != topic.type) {
        throw BagError(dir_ + ": topic " + topic.name + " declared with two types");
      }
      return;
    }
    TopicInfo t = topic;
    t.message_count = 0;
    if (t.serialization_format.empty()) t.serialization_format = "cdr";
    if (t.offered_qos_profiles.empty()) t.offered_qos_profiles = default_offered_qos_profiles();
    storage_->add_topic(t, message_definition);
    index_[t.name] = topics_.size();
    topics_.push_back(std::move(t));
  }

  void write(const std::string& topic, int64_t log_time_ns,
             std::span<const uint8_t> data) override {
    if (closed_) throw BagError(dir_ + ": write after close");
    const auto it = index_.find(topic);
    if (it == index_.end()) throw BagError(dir_ + ": write to undeclared topic " + topic);
    storage_->write(topic, log_time_ns, data);
    ++topics_[it->second].message_count;
    start_ns_ = count_ ? std::min(start_ns_, log_time_ns) : log_time_ns;
    end_ns_ = count_ ? std::max(end_ns_, log_time_ns) : log_time_ns;
    ++count_;
  }

  void close() override {
    if (closed_) return;
    closed_ = true;
    BagMetadata m;
    m.version = metadata_version_for(options_.distro);
    m.storage_identifier = storage_identifier(options_.format);
    m.starting_time_ns = start_ns_;
    m.duration_ns = end_ns_ - start_ns_;
    m.message_count = count_;
    m.topics = topics_;
    m.relative_file_paths = {file_name_};
    m.files = {BagFileInfo{file_name_, start_ns_, end_ns_ - start_ns_, count_}};
    m.ros_distro = distro_name(options_.distro);
    const std::string yaml = emit_metadata_yaml(m);
    storage_->finish(yaml, m.version);
    storage_.reset();
    const fs::path path = fs::path(dir_) / "metadata.yaml";
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << yaml;
    out.close();
    if (!out) throw BagError(path.string() + ": cannot write");
  }

 private:
  std::string dir_;
  BagWriteOptions options_;
  std::string file_name_;
  std::unique_ptr<StorageFileWriter> storage_;
  std::vector<TopicInfo> topics_;
  std::map<std::string, size_t> index_;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  uint64_t count_ = 0;
  bool closed_ = false;
};

}  // namespace
}  // namespace frlio::io::rosbag2

namespace frlio::io {

std::unique_ptr<BagWriter> create_bag(const std::string& dir, const BagWriteOptions& options) {
  return std::make_unique<rosbag2::DirectoryWriter>(dir, options);
}

}  // namespace frlio::io
