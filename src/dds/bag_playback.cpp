#include "dds/bag_playback.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <thread>

#include "dds/publisher.hpp"
#include "dds/ros2_names.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/codec/ros1.hpp"

namespace frlio::dds {
namespace {

struct PlayedTopic {
  std::unique_ptr<Publisher> publisher;
  std::size_t stats_index = 0;
  bool ros1 = false;
};

}  // namespace

PlayReport play_bag(Participant& participant, io::BagReader& bag, const PlayOptions& options,
                    const std::function<bool()>& keep_going) {
  if (!(options.rate > 0)) throw DdsError("dds play: rate must be > 0");
  PlayReport report;
  std::map<std::string, PlayedTopic> played;
  std::vector<std::string> filter;
  for (const io::TopicInfo& t : bag.topics()) {
    PlayTopicStats s{t.name, t.type, "", 0, 0, "", ""};
    const bool wanted =
        options.topics.empty() ||
        std::find(options.topics.begin(), options.topics.end(), t.name) != options.topics.end();
    const bool ros1 = t.serialization_format == "ros1";
    const std::string ros_type = ros1 ? io::codec::ros1_to_ros2_type(t.type).value_or("") : t.type;
    if (!wanted) {
      s.skipped = "not selected";
    } else if (!ros1 && t.serialization_format != "cdr") {
      s.skipped = "serialization " + t.serialization_format + " is not CDR";
    } else if (!is_supported_ros_type(ros_type) ||
               (ros1 && !io::codec::is_ros1_transcodable(t.type))) {
      s.skipped = "type " + t.type + " is not supported on DDS";
    } else if (!ros_topic_to_dds(t.name)) {
      s.skipped = "not a valid ROS 2 topic name";
    } else {
      s.ros_type = ros_type;
      PlayedTopic p;
      p.publisher = std::make_unique<Publisher>(participant, t.name, ros_type, options.qos);
      p.stats_index = report.topics.size();
      p.ros1 = ros1;
      played.emplace(t.name, std::move(p));
      filter.push_back(t.name);
    }
    report.topics.push_back(std::move(s));
  }
  if (played.empty()) return report;

  if (options.wait_for_subscribers.count() > 0) {
    // The first match starts the grace for the other played topics; with none, report the
    // first topic's failure.
    const auto deadline = std::chrono::steady_clock::now() + options.wait_for_subscribers;
    auto count_matched = [&played] {
      std::size_t n = 0;
      for (auto& [name, p] : played) n += p.publisher->status().matched > 0 ? 1 : 0;
      return n;
    };
    std::size_t matched = 0;
    while ((matched = count_matched()) == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const bool any = matched > 0;
    // The rest of a consumer's readers follow within milliseconds; a topic nobody reads costs
    // the grace once.
    const auto grace_end =
        std::min(deadline, std::chrono::steady_clock::now() + options.match_grace);
    while (any && matched < played.size() && std::chrono::steady_clock::now() < grace_end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      matched = count_matched();
    }
    if (!any) {
      report.match_warning = "no subscriber matched " + played.begin()->first +
                             (played.size() > 1 ? " or any other played topic" : "") + " within " +
                             std::to_string(options.wait_for_subscribers.count()) + " ms";
    }
    for (auto& [name, p] : played) {
      const EndpointStatus st = p.publisher->status();
      if (st.incompatible_qos_total > 0) {
        // The same wording and hint as wait_for_match gives a subscriber.
        report.match_warning = "QoS mismatch on " + name + ": " + st.incompatible_policy + " (" +
                               std::to_string(st.incompatible_qos_total) +
                               " incompatible reader(s))";
        if (!st.incompatible_detail.empty()) report.match_warning += "; " + st.incompatible_detail;
        break;
      }
    }
  }

  bag.set_topic_filter(filter);
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<uint8_t> cdr;
  io::BagMessageView view;
  bool stop = false;
  while (!stop) {
    bag.seek(bag.start_time_ns());
    const int64_t bag_start = bag.start_time_ns();
    const auto loop_start = std::chrono::steady_clock::now();
    while (bag.next(view)) {
      if (keep_going && !keep_going()) {
        stop = true;
        break;
      }
      const auto it = played.find(view.topic->name);
      if (it == played.end()) continue;
      const auto due = loop_start + std::chrono::nanoseconds(static_cast<int64_t>(
                                        double(view.log_time_ns - bag_start) / options.rate));
      std::this_thread::sleep_until(due);
      const double late_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due).count();
      report.max_lateness_ms = std::max(report.max_lateness_ms, late_ms);
      PlayTopicStats& s = report.topics[it->second.stats_index];
      PublishResult r;
      if (it->second.ros1) {
        io::codec::TranscodeResult t = io::codec::transcode_ros1_to_cdr(s.bag_type, view.data);
        if (t.cdr.empty()) {
          ++s.rejected;
          s.last_error = t.status.message();
          continue;
        }
        r = it->second.publisher->publish_cdr(t.cdr);
      } else {
        r = it->second.publisher->publish_cdr(view.data);
      }
      if (r.ok) {
        ++s.published;
        ++report.published;
      } else {
        ++s.rejected;
        s.last_error = r.error;
      }
    }
    ++report.loops_done;
    if (!options.loop) break;
  }
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

}  // namespace frlio::dds
