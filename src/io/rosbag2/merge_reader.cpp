// K-way merge of split bag files by log time.
#include "io/rosbag2/merge_reader.hpp"

namespace frlio::io::rosbag2 {

MergeReader::MergeReader(std::vector<std::unique_ptr<BagReader>> parts,
                         std::vector<std::string> files, std::vector<BagIssue> issues)
    : files_(std::move(files)) {
  if (parts.empty()) throw BagError("MergeReader: no readable storage file");
  for (BagIssue& issue : issues) own_.add(std::move(issue));
  bool any_time = false;
  for (size_t p = 0; p < parts.size(); ++p) {
    Part part;
    part.reader = std::move(parts[p]);
    const std::string file = p < files_.size() ? files_[p] : std::string();
    for (const TopicInfo& t : part.reader->topics()) {
      size_t merged = topics_.size();
      for (size_t i = 0; i < topics_.size(); ++i) {
        if (topics_[i].name == t.name) merged = i;
      }
      if (merged == topics_.size()) {
        topics_.push_back(t);
      } else {
        if (topics_[merged].type != t.type) {
          own_.add(file, 0, t.name,
                   "type " + t.type + " differs from " + topics_[merged].type +
                       " in an earlier file; messages are reported under the first type");
        }
        topics_[merged].message_count += t.message_count;
      }
      part.topic_map.push_back(merged);
    }
    if (part.reader->start_time_ns() != 0 || part.reader->end_time_ns() != 0) {
      start_ns_ = any_time ? std::min(start_ns_, part.reader->start_time_ns())
                           : part.reader->start_time_ns();
      end_ns_ =
          any_time ? std::max(end_ns_, part.reader->end_time_ns()) : part.reader->end_time_ns();
      any_time = true;
    }
    parts_.push_back(std::move(part));
  }
  prime();
}

std::string MergeReader::message_definition(const std::string& type) const {
  for (const Part& part : parts_) {
    std::string def = part.reader->message_definition(type);
    if (!def.empty()) return def;
  }
  return {};
}

void MergeReader::advance(size_t index) {
  Part& part = parts_[index];
  part.has_current = part.reader->next(part.current);
  if (!part.has_current) return;
  if (part.current.log_time_ns < part.last_time_ns) {
    own_.add(index < files_.size() ? files_[index] : std::string(), 0,
             part.current.topic ? part.current.topic->name : std::string(),
             "timestamp " + std::to_string(part.current.log_time_ns) + " goes back from " +
                 std::to_string(part.last_time_ns) + " within one file");
  }
  part.last_time_ns = part.current.log_time_ns;
}

void MergeReader::prime() {
  pending_advance_ = SIZE_MAX;
  for (size_t i = 0; i < parts_.size(); ++i) {
    parts_[i].last_time_ns = INT64_MIN;
    advance(i);
  }
}

void MergeReader::set_topic_filter(const std::vector<std::string>& topics) {
  for (Part& part : parts_) part.reader->set_topic_filter(topics);
  prime();
}

void MergeReader::seek(int64_t t_ns) {
  for (Part& part : parts_) part.reader->seek(t_ns);
  prime();
}

bool MergeReader::next(BagMessageView& out) {
  if (pending_advance_ != SIZE_MAX) {
    advance(pending_advance_);
    pending_advance_ = SIZE_MAX;
  }
  // Few parts (split bags have a handful of files): a linear scan beats a heap here.
  size_t best = SIZE_MAX;
  for (size_t i = 0; i < parts_.size(); ++i) {
    if (parts_[i].has_current &&
        (best == SIZE_MAX || parts_[i].current.log_time_ns < parts_[best].current.log_time_ns)) {
      best = i;
    }
  }
  if (best == SIZE_MAX) return false;
  Part& part = parts_[best];
  out = part.current;
  // Map the child's topic pointer to the merged topic list.
  const auto& child_topics = part.reader->topics();
  if (part.current.topic >= child_topics.data() &&
      part.current.topic < child_topics.data() + child_topics.size()) {
    out.topic =
        &topics_[part.topic_map[static_cast<size_t>(part.current.topic - child_topics.data())]];
  }
  pending_advance_ = best;
  return true;
}

const std::vector<BagIssue>& MergeReader::issues() const {
  all_issues_ = own_.issues();
  for (const Part& part : parts_) {
    const auto& child = part.reader->issues();
    all_issues_.insert(all_issues_.end(), child.begin(), child.end());
  }
  return all_issues_;
}

}  // namespace frlio::io::rosbag2
