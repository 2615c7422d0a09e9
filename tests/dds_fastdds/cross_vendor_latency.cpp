// Cross-vendor latency on loopback (not a test; run by hand): frlio::dds (Cyclone) → Fast DDS for
// nav_msgs/Odometry, and Fast DDS → frlio::dds for sensor_msgs/Imu, N messages at R Hz, reliable
// ROS default QoS, one process (both stacks talk over loopback UDP). Each message carries its send
// time (CLOCK_REALTIME) in header.stamp; the receiver subtracts it when it takes the sample.
// Usage: frlio_fastdds_latency [COUNT=1000] [RATE_HZ=200]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "../dds/test_domain.hpp"
#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"
#include "fastcdr_ros2_types.hpp"
#include "fastdds_loopback.hpp"

namespace frlio::fastdds_test {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

void print_stats(const char* what, std::vector<double> us, int sent) {
  if (us.empty()) {
    std::printf("%-34s received 0/%d\n", what, sent);
    return;
  }
  std::sort(us.begin(), us.end());
  const auto pct = [&](double p) {
    return us[static_cast<std::size_t>(p * double(us.size() - 1))];
  };
  std::printf("%-34s received %zu/%d  latency us p50 %.0f  p90 %.0f  p99 %.0f  max %.0f\n", what,
              us.size(), sent, pct(0.5), pct(0.9), pct(0.99), us.back());
}

/// Cyclone writer → Fast DDS reader, Odometry.
void cyclone_to_fastdds(const dds::ParticipantOptions& opts, int count, double rate_hz) {
  dds::Participant cyclone(opts);
  fastdds_test::LoopbackParticipant fast(opts.domain_id);
  fdds::DataReader* reader = fast.reader(
      fast.topic("rt/odom", fdds::TypeSupport(new fastdds_test::RosTopicType<io::msg::Odometry>(
                                "nav_msgs::msg::dds_::Odometry_"))),
      fastdds_test::ros_default_reader_qos());
  dds::Publisher pub(cyclone, "/odom", "nav_msgs/msg/Odometry");
  if (!pub.wait_for_subscribers(20s).ok || !fastdds_test::wait_for_writer(reader, 20s)) {
    std::printf("cyclone -> fastdds: no match\n");
    return;
  }
  std::vector<double> latency_us;
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    std::this_thread::sleep_until(start +
                                  std::chrono::duration_cast<std::chrono::nanoseconds>(period * i));
    io::msg::Odometry m;
    m.header.frame_id = "odom";
    m.child_frame_id = "body";
    m.header.stamp = io::msg::Time::from_ns(realtime_ns());
    pub.publish(m);
    const auto give_up = std::chrono::steady_clock::now() + 50ms;
    bool got = false;
    while (!got && std::chrono::steady_clock::now() < give_up) {
      reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 1'000'000));
      io::msg::Odometry r;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        latency_us.push_back(double(realtime_ns() - r.header.stamp.to_ns()) * 1e-3);
        got = true;
      }
    }
  }
  print_stats("frlio::dds (Cyclone) -> Fast DDS", latency_us, count);
}

/// Fast DDS writer → Cyclone reader, Imu.
void fastdds_to_cyclone(const dds::ParticipantOptions& opts, int count, double rate_hz) {
  dds::Participant cyclone(opts);
  dds::Subscriber sub(cyclone, "/livox/imu", "sensor_msgs/msg/Imu");
  fastdds_test::LoopbackParticipant fast(opts.domain_id);
  fdds::DataWriter* writer = fast.writer(
      fast.topic("rt/livox/imu", fdds::TypeSupport(new fastdds_test::RosTopicType<io::msg::Imu>(
                                     "sensor_msgs::msg::dds_::Imu_"))),
      fastdds_test::ros_default_writer_qos());
  if (!fastdds_test::wait_for_reader(writer, 20s) || !sub.wait_for_publishers(20s).ok) {
    std::printf("fastdds -> cyclone: no match\n");
    return;
  }
  std::vector<double> latency_us;
  std::vector<io::msg::Imu> got;
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    std::this_thread::sleep_until(start +
                                  std::chrono::duration_cast<std::chrono::nanoseconds>(period * i));
    io::msg::Imu m;
    m.header.frame_id = "livox_frame";
    m.header.stamp = io::msg::Time::from_ns(realtime_ns());
    writer->write(&m);
    const auto give_up = std::chrono::steady_clock::now() + 50ms;
    got.clear();
    while (got.empty() && std::chrono::steady_clock::now() < give_up) {
      sub.wait(1ms);
      sub.take(got);
    }
    for (const io::msg::Imu& r : got) {
      latency_us.push_back(double(realtime_ns() - r.header.stamp.to_ns()) * 1e-3);
    }
  }
  print_stats("Fast DDS -> frlio::dds (Cyclone)", latency_us, count);
}

}  // namespace
}  // namespace frlio::fastdds_test

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::max(1, std::atoi(argv[1])) : 1000;
  const double rate_hz = argc > 2 ? std::max(1.0, std::atof(argv[2])) : 200.0;
  using frlio::dds::test::loopback_options;
  frlio::fastdds_test::cyclone_to_fastdds(loopback_options(), count, rate_hz);
  frlio::fastdds_test::fastdds_to_cyclone(loopback_options(), count, rate_hz);
  return 0;
}
