// Bag conversion between sqlite3, MCAP and ROS 1 (read-only) through open_bag/create_bag.
#include "io/rosbag2/bag_convert.hpp"

#include <algorithm>

#include "io/codec/message_definitions.hpp"
#include "io/codec/ros1.hpp"

namespace frlio::io::rosbag2 {
namespace {

constexpr size_t kMaxWarnings = 50;

struct OutTopic {
  bool copy = false;
  bool transcode = false;
  std::string out_type;
};

void warn(ConvertReport& report, std::string text) {
  if (report.warnings.size() < kMaxWarnings) report.warnings.push_back(std::move(text));
}

}  // namespace

ConvertReport convert_bag(const std::string& in, const std::string& out,
                          const ConvertOptions& options) {
  ConvertReport report;
  std::unique_ptr<BagReader> reader = open_bag(in);
  for (const std::string& want : options.topics) {
    const auto& ts = reader->topics();
    if (std::none_of(ts.begin(), ts.end(), [&](const TopicInfo& t) { return t.name == want; })) {
      report.missing_topics.push_back(want);
    }
  }
  reader->set_topic_filter(options.topics);
  std::unique_ptr<BagWriter> writer = create_bag(out, options.write);

  std::map<const TopicInfo*, OutTopic> plan;
  const std::vector<TopicInfo>& topics = reader->topics();
  for (const TopicInfo& t : topics) {
    if (!options.topics.empty() &&
        std::find(options.topics.begin(), options.topics.end(), t.name) == options.topics.end()) {
      continue;
    }
    OutTopic o;
    TopicInfo declared = t;
    declared.message_count = 0;
    std::string definition;
    if (t.serialization_format == "ros1") {
      if (!codec::is_ros1_transcodable(t.type)) {
        report.skipped_unsupported[t.name + " (" + t.type + ")"] = t.message_count;
        plan[&t] = o;
        continue;
      }
      o.transcode = true;
      o.out_type = codec::ros1_to_ros2_type(t.type).value_or(t.type);
      declared.type = o.out_type;
      declared.serialization_format = "cdr";
      declared.offered_qos_profiles.clear();  // the writer fills rosbag2's default
      declared.type_description_hash.clear();
      definition = codec::ros2msg_schema(o.out_type).value_or("");
    } else {
      o.out_type = t.type;
      definition = reader->message_definition(t.type);
      if (definition.empty()) definition = codec::ros2msg_schema(t.type).value_or("");
    }
    o.copy = true;
    writer->add_topic(declared, definition);
    plan[&t] = o;
  }

  BagMessageView m;
  while (reader->next(m)) {
    ++report.messages_read;
    const auto it = plan.find(m.topic);
    if (it == plan.end() || !it->second.copy) continue;
    if (!it->second.transcode) {
      writer->write(m.topic->name, m.log_time_ns, m.data);
      ++report.messages_written;
      continue;
    }
    const codec::TranscodeResult r = codec::transcode_ros1_to_cdr(m.topic->type, m.data);
    const bool inconsistent = r.status.error == codec::DecodeError::kInconsistent;
    if ((r.status.ok() || inconsistent) && !r.cdr.empty()) {
      writer->write(m.topic->name, m.log_time_ns, r.cdr);
      ++report.messages_written;
      if (inconsistent) ++report.inconsistent_kept;
    } else {
      ++report.transcode_failures[m.topic->name];
      warn(report, m.topic->name + " at t=" + std::to_string(m.log_time_ns) +
                       " ns: " + r.status.message() + "; dropped");
    }
  }
  writer->close();
  report.input_issues = reader->issues();
  return report;
}

}  // namespace frlio::io::rosbag2
