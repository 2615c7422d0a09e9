// ROS 1 bag reader on librosbag-storage (Debian), with every exception caught at this edge.
#include "io/rosbag2/ros1_reader.hpp"

#include "io/rosbag2/ros1_linear_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <span>

#ifdef FRLIO_HAVE_ROSBAG
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/query.h>
#include <rosbag/view.h>
#endif

namespace frlio::io::rosbag2 {

#ifdef FRLIO_HAVE_ROSBAG

namespace {

constexpr const char* kNotVersion2 = "only ROS 1 bag format 2.0 is supported";

int64_t to_ns(const ros::Time& t) {
  return static_cast<int64_t>(t.sec) * 1'000'000'000 + static_cast<int64_t>(t.nsec);
}

ros::Time from_ns(int64_t ns) {
  if (ns <= 0) return ros::TIME_MIN;
  const int64_t max_ns = static_cast<int64_t>(UINT32_MAX) * 1'000'000'000 + 999'999'999;
  if (ns >= max_ns) return ros::TIME_MAX;
  return ros::Time(static_cast<uint32_t>(ns / 1'000'000'000),
                   static_cast<uint32_t>(ns % 1'000'000'000));
}

}  // namespace

/// librosbag trusts record header field lengths (ros::Header::parse reads past the header on a
/// crafted length: found by fuzz_io_bag_open under ASan). Before handing a file to it, walk the
/// record structure ourselves: every top-level record, and the records inside uncompressed
/// chunks. Returns an empty string when the layout is sound, else the problem with its offset.
/// (bz2/lz4 chunk contents are integrity-checked by the decompressors, not walked here.)
/// librosbag also allocates a chunk's claimed uncompressed `size` before decompressing, so an
/// absurd size (over `max_chunk_bytes`, or an uncompressed chunk whose size is not its length)
/// counts as damage too.
std::string validate_layout(std::span<const uint8_t> b, uint64_t max_chunk_bytes) {
  const std::string magic = "#ROSBAG V2.0\n";
  if (b.size() < magic.size() || std::memcmp(b.data(), magic.data(), magic.size()) != 0) {
    return kNotVersion2;
  }
  auto u32 = [&b](size_t at) {
    return uint32_t{b[at]} | (uint32_t{b[at + 1]} << 8) | (uint32_t{b[at + 2]} << 16) |
           (uint32_t{b[at + 3]} << 24);
  };
  // Walks records in [begin, end); `depth` 0 = file level (recurses once into "none" chunks).
  std::function<std::string(size_t, size_t, int)> walk = [&](size_t pos, size_t end,
                                                             int depth) -> std::string {
    while (pos < end) {
      if (end - pos < 4) return "record header length cut at byte " + std::to_string(pos);
      const size_t header_len = u32(pos);
      const size_t header_at = pos + 4;
      if (header_len > end - header_at) {
        return "record header at byte " + std::to_string(pos) + " claims " +
               std::to_string(header_len) + " bytes beyond the end";
      }
      bool none_chunk = false;
      bool chunk = false;
      std::optional<uint64_t> chunk_size;
      for (size_t f = header_at; f < header_at + header_len;) {
        if (header_at + header_len - f < 4) return "header field cut at byte " + std::to_string(f);
        const size_t field_len = u32(f);
        if (field_len > header_at + header_len - f - 4) {
          return "header field at byte " + std::to_string(f) + " claims " +
                 std::to_string(field_len) + " bytes beyond its header";
        }
        const std::string field(reinterpret_cast<const char*>(&b[f + 4]), field_len);
        if (field.find('=') == std::string::npos) {
          return "header field at byte " + std::to_string(f) + " has no '='";
        }
        if (field == std::string("op=\x05", 4)) chunk = true;
        if (field == "compression=none") none_chunk = true;
        if (field_len == 9 && field.rfind("size=", 0) == 0) chunk_size = u32(f + 4 + 5);
        f += 4 + field_len;
      }
      const size_t data_len_at = header_at + header_len;
      if (end - data_len_at < 4)
        return "record data length cut at byte " + std::to_string(data_len_at);
      const size_t data_len = u32(data_len_at);
      if (data_len > end - data_len_at - 4) {
        return "record data at byte " + std::to_string(data_len_at) + " claims " +
               std::to_string(data_len) + " bytes beyond the end";
      }
      if (chunk && chunk_size && *chunk_size > max_chunk_bytes) {
        return "chunk at byte " + std::to_string(pos) + " claims an uncompressed size of " +
               std::to_string(*chunk_size) + " bytes (limit " + std::to_string(max_chunk_bytes) +
               ")";
      }
      if (chunk && none_chunk && chunk_size && *chunk_size != data_len) {
        return "uncompressed chunk at byte " + std::to_string(pos) + " holds " +
               std::to_string(data_len) + " bytes, its header says " + std::to_string(*chunk_size);
      }
      if (depth == 0 && chunk && none_chunk) {
        std::string inner = walk(data_len_at + 4, data_len_at + 4 + data_len, 1);
        if (!inner.empty()) return inner;
      }
      pos = data_len_at + 4 + data_len;
    }
    return {};
  };
  return walk(magic.size(), b.size(), 0);
}

struct Ros1Reader::Impl {
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool done = true;
  std::map<std::string, size_t> topic_index;
  std::map<std::string, std::string> definitions;  // by ROS 1 type
  std::vector<uint8_t> buffer;
};

bool Ros1Reader::available() {
  return true;
}

Ros1Reader::Ros1Reader(std::string path)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {}

Ros1Reader::~Ros1Reader() {
  try {
    impl_->view.reset();
    impl_->bag.close();
  } catch (...) {
    // closing a read-only bag cannot lose data
  }
}

std::unique_ptr<Ros1Reader> Ros1Reader::open(const std::string& path,
                                             const Ros1OpenOptions& options) {
  std::unique_ptr<Ros1Reader> reader(new Ros1Reader(path));
  reader->limits_ = options.limits;
  Impl& impl = *reader->impl_;
  auto read_linearly = [&](std::vector<BagIssue> why) {
    reader->linear_ = Ros1LinearReader::open(path, options.limits, std::move(why));
    return std::move(reader);
  };
  if (options.force_linear_scan) return read_linearly({});
  {
    // Mapped, not loaded: the walk touches only record headers.
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw BagError(path + ": cannot open");
    struct stat st {};
    std::string problem = "cannot stat";
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* map = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (map != MAP_FAILED) {
        problem =
            validate_layout({static_cast<const uint8_t*>(map), static_cast<size_t>(st.st_size)},
                            options.limits.max_chunk_bytes);
        ::munmap(map, static_cast<size_t>(st.st_size));
      } else {
        problem = "cannot map the file";
      }
    } else if (::fstat(fd, &st) == 0) {
      problem = "empty file";
    }
    ::close(fd);
    if (problem == kNotVersion2) throw BagError(path + ": damaged ROS 1 bag: " + problem);
    if (!problem.empty()) {
      // Never hand a damaged layout to librosbag (it over-reads); what the records before the
      // damage hold is read by the scanner.
      return read_linearly({BagIssue{
          path, 0, "",
          "damaged ROS 1 bag (" + problem + "): librosbag not used, read by linear scan"}});
    }
  }
  std::string refused;
  try {
    impl.bag.open(path, rosbag::bagmode::Read);
    rosbag::View all(impl.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      const auto found = impl.topic_index.find(c->topic);
      if (found == impl.topic_index.end()) {
        TopicInfo topic;
        topic.name = c->topic;
        topic.type = c->datatype;
        topic.serialization_format = "ros1";
        impl.topic_index[c->topic] = reader->topics_.size();
        reader->topics_.push_back(std::move(topic));
      } else if (reader->topics_[found->second].type != c->datatype) {
        reader->log_.add(path, 0, c->topic,
                         "connection with type " + c->datatype + " differs from " +
                             reader->topics_[found->second].type);
      }
      if (!c->msg_def.empty()) impl.definitions.emplace(c->datatype, c->msg_def);
    }
    for (TopicInfo& topic : reader->topics_) {
      rosbag::View one(impl.bag, rosbag::TopicQuery(topic.name));
      topic.message_count = one.size();
    }
    if (all.size() > 0) {
      reader->start_ns_ = to_ns(all.getBeginTime());
      reader->end_ns_ = to_ns(all.getEndTime());
    }
    reader->rebuild_view();
  } catch (const std::exception& e) {
    refused = e.what();
  } catch (...) {
    refused = "unknown error from librosbag";
  }
  if (refused.empty()) return reader;
  // Typically an unindexed bag (recording cut before the index was written): scan it instead.
  impl.view.reset();
  impl.topic_index.clear();
  impl.definitions.clear();
  reader->topics_.clear();
  reader->log_ = IssueLog();
  try {
    impl.bag.close();
  } catch (...) {
    // a half-opened read-only bag cannot lose data
  }
  return read_linearly({BagIssue{
      path, 0, "",
      "librosbag cannot open it (" + refused + "): index missing or broken, read by linear scan"}});
}

std::string Ros1Reader::message_definition(const std::string& type) const {
  if (linear_) return linear_->message_definition(type);
  const auto it = impl_->definitions.find(type);
  return it == impl_->definitions.end() ? std::string() : it->second;
}

void Ros1Reader::rebuild_view() {
  Impl& impl = *impl_;
  impl.done = true;
  delivered_any_ = false;
  try {
    impl.view.reset();
    if (filter_.empty()) {
      impl.view = std::make_unique<rosbag::View>(impl.bag, from_ns(seek_ns_));
    } else {
      impl.view =
          std::make_unique<rosbag::View>(impl.bag, rosbag::TopicQuery(filter_), from_ns(seek_ns_));
    }
    impl.it = impl.view->begin();
    impl.done = impl.it == impl.view->end();
  } catch (const std::exception& e) {
    log_.add(path_, 0, "", std::string("cannot index messages: ") + e.what());
  } catch (...) {
    log_.add(path_, 0, "", "cannot index messages: unknown error from librosbag");
  }
}

void Ros1Reader::set_topic_filter(const std::vector<std::string>& topics) {
  if (linear_) return linear_->set_topic_filter(topics);
  filter_ = topics;
  seek_ns_ = 0;
  rebuild_view();
}

void Ros1Reader::seek(int64_t t_ns) {
  if (linear_) return linear_->seek(t_ns);
  seek_ns_ = t_ns;
  rebuild_view();
}

bool Ros1Reader::next(BagMessageView& out) {
  if (linear_) return linear_->next(out);
  Impl& impl = *impl_;
  if (impl.done) return false;
  std::string topic_name;
  try {
    const rosbag::MessageInstance& m = *impl.it;
    topic_name = m.getTopic();
    impl.buffer.resize(m.size());
    ros::serialization::OStream stream(impl.buffer.data(),
                                       static_cast<uint32_t>(impl.buffer.size()));
    m.write(stream);
    const auto found = impl.topic_index.find(topic_name);
    if (found == impl.topic_index.end()) {
      log_.add(path_, 0, topic_name, "message on a topic without a connection record");
      impl.done = true;
      return false;
    }
    out.topic = &topics_[found->second];
    out.log_time_ns = to_ns(m.getTime());
    out.publish_time_ns = out.log_time_ns;
    out.data = std::span<const uint8_t>(impl.buffer.data(), impl.buffer.size());
    if (delivered_any_ && out.log_time_ns == last_time_ns_) {
      ++delivered_at_last_time_;
    } else {
      delivered_any_ = true;
      last_time_ns_ = out.log_time_ns;
      delivered_at_last_time_ = 1;
    }
    ++impl.it;
    impl.done = impl.it == impl.view->end();
    return true;
  } catch (const std::exception& e) {
    return continue_linearly(std::string("librosbag: ") + e.what(), out);
  } catch (...) {
    return continue_linearly("librosbag: unknown error", out);
  }
}

bool Ros1Reader::continue_linearly(const std::string& why, BagMessageView& out) {
  impl_->done = true;
  std::vector<BagIssue> issues = log_.issues();
  issues.push_back(BagIssue{path_, 0, "", why + "; continuing by linear scan"});
  try {
    auto linear = Ros1LinearReader::open(path_, limits_, std::move(issues));
    linear->set_topic_filter(filter_);
    if (delivered_any_) {
      linear->seek_past(last_time_ns_, delivered_at_last_time_);
    } else {
      linear->seek(seek_ns_);
    }
    linear_ = std::move(linear);
  } catch (const BagError& e) {
    log_.add(path_, 0, "",
             why + "; the linear scan cannot go on either (" + e.what() + "); reading stops here");
    return false;
  }
  return linear_->next(out);
}

#else  // !FRLIO_HAVE_ROSBAG

struct Ros1Reader::Impl {};
bool Ros1Reader::available() {
  return false;
}
Ros1Reader::Ros1Reader(std::string path) : path_(std::move(path)) {}
Ros1Reader::~Ros1Reader() = default;
std::unique_ptr<Ros1Reader> Ros1Reader::open(const std::string& path, const Ros1OpenOptions&) {
  throw BagError(path + ": ROS 1 bag support is not built (configure with -DFRLIO_WITH_ROS1=ON)");
}
std::string Ros1Reader::message_definition(const std::string&) const {
  return {};
}
void Ros1Reader::rebuild_view() {}
void Ros1Reader::set_topic_filter(const std::vector<std::string>&) {}
void Ros1Reader::seek(int64_t) {}
bool Ros1Reader::next(BagMessageView&) {
  return false;
}

#endif

}  // namespace frlio::io::rosbag2
