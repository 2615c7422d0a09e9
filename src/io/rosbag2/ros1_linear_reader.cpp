// Ros1LinearReader: rosbag::View's merge over the messages a linear scan found.
#include "io/rosbag2/ros1_linear_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

namespace frlio::io::rosbag2 {
namespace {

/// ros::TIME_MIN (0 s 1 ns) .. ros::TIME_MAX, as librosbag's View bounds a query.
constexpr int64_t kTimeMinNs = 1;
constexpr int64_t kTimeMaxNs = static_cast<int64_t>(UINT32_MAX) * 1'000'000'000 + 999'999'999;
/// Decompressed chunks kept for iteration (messages of neighbouring chunks interleave in time).
constexpr uint64_t kCacheBudgetBytes = uint64_t{256} << 20;
constexpr size_t kCacheMaxChunks = 8;

int64_t view_start(int64_t t_ns) {
  return std::clamp(t_ns, kTimeMinNs, kTimeMaxNs);
}

size_t first_at_or_after(const std::vector<Ros1MessageEntry>& entries, int64_t t_ns) {
  const auto it =
      std::lower_bound(entries.begin(), entries.end(), t_ns,
                       [](const Ros1MessageEntry& e, int64_t t) { return e.time_ns < t; });
  return static_cast<size_t>(it - entries.begin());
}

}  // namespace

Ros1LinearReader::Ros1LinearReader(std::string name, std::span<const uint8_t> bytes, void* mapping,
                                   size_t mapping_bytes)
    : name_(std::move(name)), bytes_(bytes), mapping_(mapping), mapping_bytes_(mapping_bytes) {}

Ros1LinearReader::~Ros1LinearReader() {
  if (mapping_ != nullptr) ::munmap(mapping_, mapping_bytes_);
}

std::unique_ptr<Ros1LinearReader> Ros1LinearReader::open(const std::string& path,
                                                         const Ros1ScanLimits& limits,
                                                         std::vector<BagIssue> prior_issues) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw BagError(path + ": cannot open");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size <= 0) {
    ::close(fd);
    throw BagError(path + ": empty or unreadable file");
  }
  const auto size = static_cast<size_t>(st.st_size);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) throw BagError(path + ": cannot map the file");
  std::unique_ptr<Ros1LinearReader> reader(
      new Ros1LinearReader(path, {static_cast<const uint8_t*>(map), size}, map, size));
  reader->load(limits, std::move(prior_issues));
  return reader;
}

std::unique_ptr<Ros1LinearReader> Ros1LinearReader::over_bytes(const std::string& name,
                                                               std::span<const uint8_t> bytes,
                                                               const Ros1ScanLimits& limits,
                                                               std::vector<BagIssue> prior_issues) {
  std::unique_ptr<Ros1LinearReader> reader(new Ros1LinearReader(name, bytes, nullptr, 0));
  reader->load(limits, std::move(prior_issues));
  return reader;
}

void Ros1LinearReader::load(const Ros1ScanLimits& limits, std::vector<BagIssue> prior_issues) {
  for (BagIssue& issue : prior_issues) log_.add(std::move(issue));
  scan_ = scan_ros1_bag(bytes_, name_, limits);
  for (const BagIssue& issue : scan_.issues) log_.add(issue);
  // librosbag keeps each connection's index in a multiset ordered by time; equal times stay in
  // insertion (file) order, which stable_sort reproduces.
  for (auto& [id, entries] : scan_.messages) {
    std::stable_sort(
        entries.begin(), entries.end(),
        [](const Ros1MessageEntry& a, const Ros1MessageEntry& b) { return a.time_ns < b.time_ns; });
  }
  // Topics as Ros1Reader lists them: connections with a visible message, in id order.
  std::map<std::string, size_t> topic_index;
  uint64_t visible = 0;
  start_ns_ = INT64_MAX;
  end_ns_ = INT64_MIN;
  for (const auto& [id, entries] : scan_.messages) {
    const size_t first = first_at_or_after(entries, kTimeMinNs);
    if (first == entries.size()) continue;
    const Ros1Connection& c = scan_.connections.at(id);
    auto [found, added] = topic_index.try_emplace(c.topic, topics_.size());
    if (added) {
      TopicInfo topic;
      topic.name = c.topic;
      topic.type = c.type;
      topic.serialization_format = "ros1";
      topics_.push_back(std::move(topic));
    } else if (topics_[found->second].type != c.type) {
      log_.add(name_, 0, c.topic,
               "connection with type " + c.type + " differs from " + topics_[found->second].type);
    }
    if (!c.definition.empty()) definitions_.emplace(c.type, c.definition);
    topic_of_connection_[id] = found->second;
    topics_[found->second].message_count += entries.size() - first;
    visible += entries.size() - first;
    start_ns_ = std::min(start_ns_, entries[first].time_ns);
    end_ns_ = std::max(end_ns_, entries.back().time_ns);
  }
  if (visible == 0) {
    std::string why = "no message could be read";
    // The first few problems say why (the last one is where the walk stopped).
    const auto& issues = log_.issues();
    for (size_t i = 0; i < issues.size(); ++i) {
      if (i == 3 && issues.size() > 4) {
        why += "; …";
        i = issues.size() - 1;
      }
      const BagIssue& issue = issues[i];
      why += "; ";
      if (issue.offset != 0) why += "at byte " + std::to_string(issue.offset) + ": ";
      why += issue.problem;
    }
    throw BagError(name_ + ": cannot read ROS 1 bag: " + why);
  }
  rebuild_view();
}

std::string Ros1LinearReader::message_definition(const std::string& type) const {
  const auto it = definitions_.find(type);
  return it == definitions_.end() ? std::string() : it->second;
}

void Ros1LinearReader::set_topic_filter(const std::vector<std::string>& topics) {
  filter_ = topics;
  seek_ns_ = 0;
  rebuild_view();
}

void Ros1LinearReader::seek(int64_t t_ns) {
  seek_ns_ = t_ns;
  rebuild_view();
}

void Ros1LinearReader::seek_past(int64_t t_ns, uint64_t already_delivered) {
  seek(t_ns);
  for (uint64_t i = 0; i < already_delivered && !cursors_.empty(); ++i) {
    Cursor& cursor = cursors_.back();
    const Range& range = ranges_[cursor.range];
    if ((*range.entries)[cursor.pos].time_ns != t_ns) break;
    if (++cursor.pos == range.entries->size()) cursors_.pop_back();
    sort_cursors();
  }
}

void Ros1LinearReader::rebuild_view() {
  // rosbag::View::updateQueries: one range per matching connection in id order, then
  // View::iterator::populate.
  ranges_.clear();
  cursors_.clear();
  const int64_t start = view_start(seek_ns_);
  for (const auto& [id, entries] : scan_.messages) {
    const auto topic = topic_of_connection_.find(id);
    if (topic == topic_of_connection_.end()) continue;
    if (!filter_.empty() &&
        std::find(filter_.begin(), filter_.end(), topics_[topic->second].name) == filter_.end()) {
      continue;
    }
    const size_t first = first_at_or_after(entries, start);
    if (first == entries.size()) continue;
    cursors_.push_back(Cursor{ranges_.size(), first});
    ranges_.push_back(Range{&entries, topic->second});
  }
  sort_cursors();
}

void Ros1LinearReader::sort_cursors() {
  // rosbag::ViewIterHelperCompare with std::sort, so ties between connections resolve exactly as
  // in librosbag (the earliest message is at the back).
  std::sort(cursors_.begin(), cursors_.end(), [this](const Cursor& a, const Cursor& b) {
    return (*ranges_[a.range].entries)[a.pos].time_ns > (*ranges_[b.range].entries)[b.pos].time_ns;
  });
}

std::span<const uint8_t> Ros1LinearReader::chunk_bytes(uint32_t chunk) {
  const Ros1Chunk& c = scan_.chunks[chunk];
  std::vector<uint8_t> unused;
  if (c.compression == Ros1Compression::kNone) return read_ros1_chunk(bytes_, c, unused).bytes;
  for (CachedChunk& cached : cache_) {
    if (cached.chunk == chunk) {
      cached.last_use = ++use_clock_;
      return cached.bytes;
    }
  }
  // Evict the least recently used chunks (the previous view's chunk may go: the API keeps a view
  // valid only until the next call).
  uint64_t cached_bytes = 0;
  for (const CachedChunk& cached : cache_) cached_bytes += cached.bytes.size();
  while (!cache_.empty() &&
         (cache_.size() >= kCacheMaxChunks || cached_bytes + c.size > kCacheBudgetBytes)) {
    const auto lru = std::min_element(
        cache_.begin(), cache_.end(),
        [](const CachedChunk& a, const CachedChunk& b) { return a.last_use < b.last_use; });
    cached_bytes -= lru->bytes.size();
    cache_.erase(lru);
  }
  CachedChunk loaded;
  loaded.chunk = chunk;
  loaded.last_use = ++use_clock_;
  // The scan decoded this chunk already, so a problem here means a cut chunk (expected, its
  // prefix is what the scan saw) or a file changed underneath.
  const Ros1ChunkBytes read = read_ros1_chunk(bytes_, c, loaded.bytes);
  if (!read.problem.empty() && !c.cut) {
    log_.add(name_, c.record_offset, "",
             "chunk at byte " + std::to_string(c.record_offset) + ": " + read.problem +
                 " (changed since open?)");
    return {};
  }
  cache_.push_back(std::move(loaded));
  return cache_.back().bytes;
}

bool Ros1LinearReader::next(BagMessageView& out) {
  if (failed_ || cursors_.empty()) return false;
  Cursor& cursor = cursors_.back();
  const Range& range = ranges_[cursor.range];
  const Ros1MessageEntry& e = (*range.entries)[cursor.pos];
  const std::span<const uint8_t> chunk = chunk_bytes(e.chunk);
  if (uint64_t{e.data_offset} + e.data_len > chunk.size()) {
    log_.add(name_, scan_.chunks[e.chunk].record_offset, topics_[range.topic].name,
             "message outside its chunk; reading stops here");
    failed_ = true;
    return false;
  }
  out.topic = &topics_[range.topic];
  out.log_time_ns = e.time_ns;
  out.publish_time_ns = e.time_ns;
  out.data = chunk.subspan(e.data_offset, e.data_len);
  // View::iterator::increment.
  if (++cursor.pos == range.entries->size()) cursors_.pop_back();
  sort_cursors();
  return true;
}

}  // namespace frlio::io::rosbag2
