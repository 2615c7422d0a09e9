// Publish -> receive latency of frlio::dds on loopback, publisher and subscriber in two processes
// (forked before any DDS entity exists). The publisher puts CLOCK_REALTIME in header.stamp; the
// subscriber takes the difference on arrival (same host clock).
//
//   dds_latency [odom|custom|both] [--count N]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"

namespace {

using namespace std::chrono_literals;
using frlio::dds::Participant;
using frlio::dds::ParticipantOptions;
namespace msg = frlio::io::msg;

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

msg::Time to_time(int64_t ns) {
  return {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

int64_t from_time(const msg::Time& t) {
  return int64_t(t.sec) * 1'000'000'000 + t.nanosec;
}

struct Case {
  std::string name;
  std::string topic;
  int rate_hz;
  int count;
};

template <class T>
T make_message(const Case& c) {
  T m;
  m.header.frame_id = "bench";
  if constexpr (std::is_same_v<T, msg::CustomMsg>) {
    m.points.resize(2000);  // 2000 * 20 B = 40 KB payload, like one 10 ms Mid-360 packet group
    m.point_num = 2000;
    for (std::size_t i = 0; i < m.points.size(); ++i) m.points[i].x = float(i) * 0.01f;
  } else {
    m.child_frame_id = "base_link";
  }
  (void)c;
  return m;
}

template <class T>
int publisher_child(const ParticipantOptions& opts, const Case& c) {
  Participant p(opts);
  frlio::dds::Publisher pub(p, c.topic, frlio::io::codec::ros2_type_name<T>());
  if (!pub.wait_for_subscribers(10s).ok) return 3;
  std::this_thread::sleep_for(200ms);
  T m = make_message<T>(c);
  const auto period = std::chrono::nanoseconds(1'000'000'000 / c.rate_hz);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < c.count; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    m.header.stamp = to_time(realtime_ns());
    if (!pub.publish(m).ok) return 2;
  }
  std::this_thread::sleep_for(500ms);
  return 0;
}

template <class T>
int run_case(const Case& c) {
  ParticipantOptions opts;
  opts.localhost_only = true;
  opts.domain_id = 100 + std::random_device{}() % 100;
  std::fflush(stdout);
  const pid_t child = fork();
  if (child < 0) return 1;
  if (child == 0) _exit(publisher_child<T>(opts, c));
  std::vector<double> latency_us;
  frlio::dds::SubscriberStats stats;
  {
    Participant p(opts);
    frlio::dds::Subscriber sub(p, c.topic, frlio::io::codec::ros2_type_name<T>());
    std::vector<T> got;
    std::vector<int64_t> unused;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(15 + c.count / c.rate_hz);
    while (latency_us.size() < std::size_t(c.count) &&
           std::chrono::steady_clock::now() < deadline) {
      if (!sub.wait(100ms)) continue;
      got.clear();
      sub.take(got, &unused);
      const int64_t now = realtime_ns();
      for (const T& m : got) latency_us.push_back(double(now - from_time(m.header.stamp)) * 1e-3);
    }
    stats = sub.stats();
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (latency_us.empty()) {
    std::printf("%s: nothing received (publisher exit %d)\n", c.name.c_str(), WEXITSTATUS(status));
    return 1;
  }
  std::vector<double> s = latency_us;
  std::sort(s.begin(), s.end());
  auto pct = [&](double q) { return s[std::min(s.size() - 1, std::size_t(q * double(s.size())))]; };
  std::printf(
      "%-28s %4d Hz  received %zu/%d (rejected %llu)  latency us p50 %.0f  p90 %.0f  "
      "p99 %.0f  max %.0f\n",
      c.name.c_str(), c.rate_hz, s.size(), c.count,
      static_cast<unsigned long long>(stats.rejected()), pct(0.5), pct(0.9), pct(0.99), s.back());
  return s.size() == std::size_t(c.count) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string which = "both";
  int count = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--count") == 0 && i + 1 < argc) {
      count = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--help") == 0) {
      std::printf("usage: dds_latency [odom|custom|both] [--count N]\n");
      return 0;
    } else {
      which = argv[i];
    }
  }
  int rc = 0;
  if (which == "odom" || which == "both") {
    rc |= run_case<msg::Odometry>({"nav_msgs/Odometry", "/odom", 200, count > 0 ? count : 2000});
  }
  if (which == "custom" || which == "both") {
    rc |= run_case<msg::CustomMsg>(
        {"livox CustomMsg 40 KB", "/livox/lidar", 100, count > 0 ? count : 1000});
  }
  return rc;
}
