// `frlio play` (a bag onto DDS, like `ros2 bag play`) and `frlio topic list|hz|echo` (like the
// ros2 CLI): ROS 2 on the wire through frlio::dds, no ROS installation needed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "dds/bag_playback.hpp"
#include "dds/discovery.hpp"
#include "dds/echo_format.hpp"
#include "dds/participant.hpp"
#include "dds/subscriber.hpp"
#include "io/bag/bag_reader.hpp"
#include "stop_signal.hpp"

namespace frlio::apps {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct DomainArgs {
  uint32_t domain = 0;
  bool localhost = false;
  std::string interface;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--domain", domain, "DDS domain id (ROS_DOMAIN_ID)")->check(CLI::Range(0, 232));
    cmd->add_flag("--localhost", localhost,
                  "loopback only (like ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)");
    cmd->add_option("--interface", interface, "network interface to use, e.g. eth0");
  }
  [[nodiscard]] dds::ParticipantOptions options() const {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.localhost_only = localhost;
    o.network_interface = interface;
    return o;
  }
};

/// Waits up to `timeout` for `topic` to be published by someone; nullopt if it never shows up.
std::optional<dds::DiscoveredTopic> discover(dds::Participant& p, const std::string& topic,
                                             std::chrono::milliseconds timeout) {
  dds::TopicDiscovery discovery(p);
  const auto deadline = Clock::now() + timeout;
  do {
    for (const dds::DiscoveredTopic& t : discovery.poll()) {
      if (t.ros_topic == topic) return t;
    }
    std::this_thread::sleep_for(20ms);
  } while (Clock::now() < deadline);
  return std::nullopt;
}

/// Creates a subscriber for a discovered topic, best-effort if its writer is.
std::unique_ptr<dds::Subscriber> subscribe(dds::Participant& p, const std::string& topic,
                                           std::chrono::milliseconds timeout) {
  const auto found = discover(p, topic, timeout);
  if (!found) {
    std::fprintf(stderr, "frlio: no publisher of %s found within %.1f s\n", topic.c_str(),
                 timeout.count() / 1000.0);
    return nullptr;
  }
  if (!dds::is_supported_ros_type(found->ros_type)) {
    std::fprintf(stderr, "frlio: %s has type %s, which frlio cannot decode\n", topic.c_str(),
                 found->dds_type.c_str());
    return nullptr;
  }
  dds::QosProfile qos = found->reliable ? dds::ros_default_qos() : dds::sensor_data_qos();
  qos.depth = 1000;  // history only: hz/echo must not lose samples to their own scheduling
  auto sub = std::make_unique<dds::Subscriber>(p, topic, found->ros_type, qos);
  // The writer is known, so matching is immediate unless QoS (or partition) differs: say so
  // instead of waiting silently; with nothing matched there is nothing to receive.
  const dds::MatchResult match = sub->wait_for_publishers(2s);
  if (!match.ok) {
    const bool none = match.status.matched == 0;
    std::fprintf(stderr, "frlio: %s%s\n", none ? "" : "warning: ", match.message.c_str());
    if (none && match.status.incompatible_qos_total > 0) return nullptr;
  }
  return sub;
}

struct PlayArgs {
  std::string bag;
  double rate = 1.0;
  bool loop = false;
  std::vector<std::string> topics;
  double wait_s = 1.0;
  DomainArgs domain;
};

int run_play(const PlayArgs& a) {
  StopSignal stop;  // before any DDS thread: Ctrl-C ends playback (and --loop) cleanly
  std::unique_ptr<io::BagReader> bag = io::open_bag(a.bag);
  dds::Participant participant(a.domain.options());
  dds::PlayOptions o;
  o.rate = a.rate;
  o.loop = a.loop;
  o.topics = a.topics;
  o.wait_for_subscribers = std::chrono::milliseconds(static_cast<int64_t>(a.wait_s * 1000));
  const dds::PlayReport r =
      dds::play_bag(participant, *bag, o, [&stop] { return !stop.requested(); });
  if (!r.match_warning.empty())
    std::fprintf(stderr, "frlio play: warning: %s\n", r.match_warning.c_str());
  for (const dds::PlayTopicStats& t : r.topics) {
    if (!t.skipped.empty()) {
      std::printf("  %-40s skipped: %s\n", t.topic.c_str(), t.skipped.c_str());
      continue;
    }
    std::printf("  %-40s %-36s published %llu", t.topic.c_str(), t.ros_type.c_str(),
                static_cast<unsigned long long>(t.published));
    if (t.rejected > 0) {
      std::printf(", rejected %llu (last: %s)", static_cast<unsigned long long>(t.rejected),
                  t.last_error.c_str());
    }
    std::printf("\n");
  }
  std::printf("published %llu messages in %.2f s (%d loop%s), max lateness %.2f ms\n",
              static_cast<unsigned long long>(r.published), r.wall_s, r.loops_done,
              r.loops_done == 1 ? "" : "s", r.max_lateness_ms);
  if (r.published == 0) {
    std::fprintf(stderr, "frlio play: nothing was published (no supported CDR/ROS 1 topics?)\n");
    return 1;
  }
  return 0;
}

int run_list(const DomainArgs& d, double wait_s, bool show_types) {
  dds::Participant participant(d.options());
  dds::TopicDiscovery discovery(participant);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000)));
  for (const dds::DiscoveredTopic& t : discovery.poll()) {
    if (show_types) {
      std::printf("%s [%s]\n", t.ros_topic.c_str(),
                  t.ros_type.empty() ? t.dds_type.c_str() : t.ros_type.c_str());
    } else {
      std::printf("%s\n", t.ros_topic.c_str());
    }
  }
  return 0;
}

struct HzArgs {
  std::string topic;
  std::size_t window = 100;
  double duration_s = 0;  ///< 0 = until interrupted
  double discover_s = 5;
  DomainArgs domain;
};

int run_hz(const HzArgs& a) {
  StopSignal stop;  // Ctrl-C prints the total and exits 0, like a --duration end
  dds::Participant participant(a.domain.options());
  auto sub =
      subscribe(participant, a.topic, std::chrono::milliseconds(int64_t(a.discover_s * 1000)));
  if (!sub) return 1;
  std::deque<double> intervals_s;
  std::optional<int64_t> last_ns;
  std::vector<dds::ReceivedSample> batch;
  const auto start = Clock::now();
  auto next_print = start + 1s;
  uint64_t total = 0;
  while (
      !stop.requested() &&
      (a.duration_s <= 0 || Clock::now() - start < std::chrono::duration<double>(a.duration_s))) {
    sub->wait(100ms);
    batch.clear();
    sub->take_cdr(batch, 1024);
    for (const dds::ReceivedSample& s : batch) {
      ++total;
      if (last_ns) {
        intervals_s.push_back(double(s.receive_time_ns - *last_ns) * 1e-9);
        if (intervals_s.size() > a.window) intervals_s.pop_front();
      }
      last_ns = s.receive_time_ns;
    }
    if (Clock::now() < next_print) continue;
    next_print += 1s;
    if (intervals_s.empty()) {
      std::printf("no new messages\n");
      continue;
    }
    double sum = 0, mn = intervals_s.front(), mx = intervals_s.front();
    for (double v : intervals_s) {
      sum += v;
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    const double mean = sum / double(intervals_s.size());
    double var = 0;
    for (double v : intervals_s) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / double(intervals_s.size()));
    std::printf("average rate: %.3f\n\tmin: %.6fs max: %.6fs std dev: %.6fs window: %zu\n",
                mean > 0 ? 1.0 / mean : 0.0, mn, mx, sd, intervals_s.size() + 1);
    std::fflush(stdout);
  }
  std::printf("received %llu messages on %s\n", static_cast<unsigned long long>(total),
              a.topic.c_str());
  return total > 0 ? 0 : 1;
}

struct EchoArgs {
  std::string topic;
  std::size_t count = 0;  ///< 0 = until interrupted
  std::size_t max_array = 32;
  double discover_s = 5;
  double timeout_s = 0;  ///< 0 = no limit
  DomainArgs domain;
};

int run_echo(const EchoArgs& a) {
  StopSignal stop;
  dds::Participant participant(a.domain.options());
  auto sub =
      subscribe(participant, a.topic, std::chrono::milliseconds(int64_t(a.discover_s * 1000)));
  if (!sub) return 1;
  std::vector<dds::ReceivedSample> batch;
  std::size_t printed = 0, rejected = 0;
  const auto start = Clock::now();
  while (!stop.requested() && (a.count == 0 || printed < a.count)) {
    if (a.timeout_s > 0 && Clock::now() - start > std::chrono::duration<double>(a.timeout_s)) break;
    sub->wait(100ms);
    batch.clear();
    sub->take_cdr(batch, a.count == 0 ? 64 : a.count - printed);
    for (const dds::ReceivedSample& s : batch) {
      const dds::EchoResult r = dds::cdr_to_yaml(sub->ros_type(), s.cdr, a.max_array);
      if (!r.check.ok()) {
        ++rejected;
        std::fprintf(stderr, "frlio: rejected sample on %s (%s): %s\n", a.topic.c_str(),
                     dds::to_string(r.check.reject), r.check.detail.c_str());
        continue;
      }
      std::printf("%s---\n", r.text.c_str());
      ++printed;
    }
    std::fflush(stdout);
  }
  if (rejected > 0) std::fprintf(stderr, "frlio: %zu sample(s) rejected\n", rejected);
  return printed > 0 ? 0 : 1;
}

/// Runs `f`, turning exceptions at the API edge into a message and exit code 1.
template <class F>
void guarded(CommandStatus& status, const char* what, F&& f) {
  try {
    status.exit_code = f();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frlio %s: error: %s\n", what, e.what());
    status.exit_code = 1;
  }
}

}  // namespace

void add_dds_commands(CLI::App& app, CommandStatus& status) {
  auto play = std::make_shared<PlayArgs>();
  CLI::App* p = app.add_subcommand(
      "play", "Publish a bag's topics on DDS at recorded timing (ros2 bag play)");
  p->add_option("bag", play->bag, "rosbag2 directory, .db3, .mcap or ROS 1 .bag")->required();
  p->add_option("--rate,-r", play->rate, "speed factor")->check(CLI::PositiveNumber);
  p->add_flag("--loop,-l", play->loop, "start over at the end");
  p->add_option("--topics", play->topics, "only these topics");
  p->add_option("--wait-for-subscribers", play->wait_s,
                "seconds to wait for a subscriber before playing, then up to 0.5 s for the other "
                "topics' (0 = do not wait)")
      ->check(CLI::NonNegativeNumber);
  play->domain.add_to(p);
  p->callback([play, &status] { guarded(status, "play", [&] { return run_play(*play); }); });

  CLI::App* topic = app.add_subcommand("topic", "Inspect live ROS 2 topics on DDS (ros2 topic)");
  topic->require_subcommand(1);

  auto list_domain = std::make_shared<DomainArgs>();
  auto list_wait = std::make_shared<double>(1.0);
  auto list_types = std::make_shared<bool>(false);
  CLI::App* list = topic->add_subcommand("list", "Topics published by others, from DDS discovery");
  list->add_option("--wait", *list_wait, "seconds of discovery before printing")
      ->check(CLI::NonNegativeNumber);
  list->add_flag("--show-types,-t", *list_types, "print each topic's type");
  list_domain->add_to(list);
  list->callback([=, &status] {
    guarded(status, "topic list", [&] { return run_list(*list_domain, *list_wait, *list_types); });
  });

  auto hz = std::make_shared<HzArgs>();
  CLI::App* h = topic->add_subcommand("hz", "Message rate of a topic, mean and sigma of intervals");
  h->add_option("topic", hz->topic, "e.g. /livox/imu")->required();
  h->add_option("--window,-w", hz->window, "intervals in the statistics window")
      ->check(CLI::PositiveNumber);
  h->add_option("--duration", hz->duration_s, "stop after this many seconds (0 = never)");
  h->add_option("--discover-timeout", hz->discover_s, "seconds to wait for a publisher");
  hz->domain.add_to(h);
  h->callback([hz, &status] { guarded(status, "topic hz", [&] { return run_hz(*hz); }); });

  auto echo = std::make_shared<EchoArgs>();
  CLI::App* e = topic->add_subcommand("echo", "Print a topic's messages (decoded, YAML-like)");
  e->add_option("topic", echo->topic, "e.g. /odom")->required();
  e->add_option("--count,-n", echo->count, "stop after this many messages (0 = never)");
  e->add_option("--max-array", echo->max_array, "array elements printed before '...'");
  e->add_option("--discover-timeout", echo->discover_s, "seconds to wait for a publisher");
  e->add_option("--timeout", echo->timeout_s, "give up after this many seconds (0 = never)");
  echo->domain.add_to(e);
  e->callback([echo, &status] { guarded(status, "topic echo", [&] { return run_echo(*echo); }); });
}

}  // namespace frlio::apps
