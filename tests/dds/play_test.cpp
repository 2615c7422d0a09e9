// play_bag's start: it waits for a subscriber, then briefly for the other played topics' readers,
// so a consumer whose second reader is discovered a little later still gets the first messages.
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "dds/bag_playback.hpp"
#include "dds/subscriber.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "test_domain.hpp"

namespace frlio::dds {
namespace {

using namespace std::chrono_literals;

class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("frlio_play_test_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Five Imu messages on each of /a and /b, 10 ms apart: all of them go out within 50 ms.
void write_bag(const std::string& dir) {
  auto w = io::create_bag(dir, io::BagWriteOptions{});
  const std::string type = "sensor_msgs/msg/Imu";
  const std::string def = io::codec::ros2msg_schema(type).value();
  w->add_topic(io::TopicInfo{"/a", type, "cdr", "", "", 0}, def);
  w->add_topic(io::TopicInfo{"/b", type, "cdr", "", "", 0}, def);
  for (int i = 0; i < 5; ++i) {
    io::msg::Imu m;
    m.header.stamp = {1700000000, static_cast<uint32_t>(i) * 10'000'000u};
    m.linear_acceleration = {0.0, 0.0, 9.81};
    const std::vector<uint8_t> cdr = io::codec::encode_cdr(m);
    const int64_t t = 1'700'000'000'000'000'000 + i * 10'000'000;
    w->write("/a", t, cdr);
    w->write("/b", t + 1, cdr);
  }
  w->close();
}

std::size_t drain(Subscriber& sub, std::chrono::milliseconds timeout) {
  std::vector<io::msg::Imu> got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    sub.wait(20ms);
    sub.take(got);
  }
  return got.size();
}

TEST(PlayBag, WaitsForALaterReaderOfAnotherPlayedTopic) {
  TempDir dir;
  write_bag(dir.str());
  Participant participant(test::loopback_options());
  Subscriber a(participant, "/a", "sensor_msgs/msg/Imu");
  std::unique_ptr<Subscriber> b;
  // /b's reader appears 150 ms after /a's, as a node's second subscription may.
  std::thread late([&] {
    std::this_thread::sleep_for(150ms);
    b = std::make_unique<Subscriber>(participant, "/b", "sensor_msgs/msg/Imu");
  });
  auto bag = io::open_bag(dir.str());
  PlayOptions options;
  options.wait_for_subscribers = 5000ms;
  const PlayReport report = play_bag(participant, *bag, options);
  late.join();
  EXPECT_TRUE(report.match_warning.empty()) << report.match_warning;
  EXPECT_EQ(report.published, 10u);
  EXPECT_EQ(drain(a, 500ms), 5u);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(drain(*b, 500ms), 5u);  // the first message included
}

TEST(PlayBag, ATopicNobodyReadsDelaysTheStartByTheGraceOnly) {
  TempDir dir;
  write_bag(dir.str());
  Participant participant(test::loopback_options());
  Subscriber a(participant, "/a", "sensor_msgs/msg/Imu");
  auto bag = io::open_bag(dir.str());
  PlayOptions options;
  options.wait_for_subscribers = 5000ms;
  options.match_grace = 300ms;
  const auto t0 = std::chrono::steady_clock::now();
  const PlayReport report = play_bag(participant, *bag, options);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(report.match_warning.empty()) << report.match_warning;
  EXPECT_EQ(drain(a, 500ms), 5u);
  EXPECT_GE(elapsed_s, 0.3);  // the grace for /b
  EXPECT_LT(elapsed_s, 2.0);  // not the 5 s limit
}

}  // namespace
}  // namespace frlio::dds
