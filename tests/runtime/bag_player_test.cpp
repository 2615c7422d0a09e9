// play_bag: every message reaches the runtime in order at the bag's timing, and the read-ahead
// thread runs with the scheduling the process had — not the player's SCHED_FIFO or CPU pinning,
// which it would otherwise use to decode for ms at a time on the real-time CPU.
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/bag_source.hpp"
#include "runtime/bag_player.hpp"
#include "runtime/flight_runtime.hpp"
#include "runtime/realtime_threads.hpp"
#include "sim/flight_output.hpp"

namespace frlio::runtime {
namespace {

TEST(BagPlayer, ReadAheadThreadKeepsTheProcessSchedulingAndEveryMessageArrives) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("frlio_bag_player_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  sim::FlightConfig config;
  config.trajectory = "hover";
  config.duration_s = 4.0;
  config.seed = 3;
  sim::FlightOutputOptions out;
  out.out_dir = dir.string();
  const sim::FlightOutputSummary written = sim::write_flight(config, out);

  struct NullSink : OutputSink {
    void on_odometry(const flight::FlightOutput&, int64_t) override {}
  } sink;
  FlightRuntime rt(pipeline::PipelineParams{}, RuntimeParams{}, sink);
  rt.start();
  pipeline::BagSource source(written.bag_dir, "/livox/lidar", "/livox/imu");

  int process_policy = -1;
  sched_param process_param{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &process_policy, &process_param), 0);
  cpu_set_t process_set;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(process_set), &process_set), 0);

  std::atomic<int> calls{0}, reader_policy{-1}, reader_cpus{-1};
  PlayerOptions options;
  options.fifo = true;  // refused without CAP_SYS_NICE: the reader must be normal either way
  options.cpu = last_allowed_cpu();
  options.progress = [&](double) {  // called on the read-ahead thread
    int policy = -1;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    cpu_set_t set;
    pthread_getaffinity_np(pthread_self(), sizeof(set), &set);
    reader_policy = policy;
    reader_cpus = CPU_COUNT(&set);
    ++calls;
  };
  const PlayerStats stats = play_bag(source, rt, options);
  rt.stop();

  // The schedule's σ is the bag's own: recomputed here from the IMU log times.
  pipeline::BagSource again(written.bag_dir, "/livox/lidar", "/livox/imu");
  pipeline::SourceMessage msg;
  std::vector<double> intervals_us;
  int64_t previous_ns = 0;
  while (again.next(msg)) {
    if (msg.kind != pipeline::SourceMessage::Kind::kImu) continue;
    if (previous_ns != 0)
      intervals_us.push_back(1e-3 * static_cast<double>(msg.log_time_ns - previous_ns));
    previous_ns = msg.log_time_ns;
  }
  std::filesystem::remove_all(dir);
  ASSERT_GT(intervals_us.size(), 100u);
  double mean_us = 0, var_us2 = 0;
  for (double d : intervals_us) mean_us += d;
  mean_us /= static_cast<double>(intervals_us.size());
  for (double d : intervals_us) var_us2 += (d - mean_us) * (d - mean_us);
  var_us2 /= static_cast<double>(intervals_us.size());
  EXPECT_GT(std::sqrt(var_us2), 1.0);  // the simulated transport jitter, not a constant period
  EXPECT_NEAR(stats.imu_schedule_interval_stddev_us, std::sqrt(var_us2), 0.01);
  EXPECT_TRUE(std::isfinite(stats.imu_wakeup_added_stddev_us));
  EXPECT_GE(stats.imu_wakeup_added_stddev_us, 0.0);

  EXPECT_EQ(stats.messages, static_cast<int64_t>(written.imu_messages + written.lidar_messages));
  EXPECT_EQ(rt.report().imu_samples, written.imu_messages);
  // Progress comes once a second while reading; ~1 200 messages do not fit the read-ahead (512).
  ASSERT_GT(calls.load(), 0);
  EXPECT_EQ(reader_policy.load(), process_policy);
  EXPECT_EQ(reader_cpus.load(), CPU_COUNT(&process_set));
  // The player's own thread gets its scheduling back afterwards.
  int after_policy = -1;
  sched_param after_param{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &after_policy, &after_param), 0);
  EXPECT_EQ(after_policy, process_policy);
  cpu_set_t after_set;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(after_set), &after_set), 0);
  EXPECT_TRUE(CPU_EQUAL(&process_set, &after_set));
}

}  // namespace
}  // namespace frlio::runtime
