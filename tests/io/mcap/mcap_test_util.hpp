// Helpers shared by the MCAP tests: temp files, synthetic messages, reading everything back.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "io/mcap/mcap_reader.hpp"
#include "io/mcap/mcap_writer.hpp"

namespace frlio::io::test {

/// A per-test temporary directory, removed at scope exit.
class TempDir {
 public:
  TempDir() {
    const auto base = std::filesystem::temp_directory_path();
    std::mt19937_64 rng(std::random_device{}());
    path_ = base / ("frlio_mcap_" + std::to_string(::getpid()) + "_" + std::to_string(rng()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

struct SyntheticMessage {
  std::string topic;
  int64_t log_time_ns = 0;
  int64_t publish_time_ns = 0;
  std::vector<uint8_t> data;
};

inline TopicInfo make_topic(const std::string& name, const std::string& type) {
  TopicInfo t;
  t.name = name;
  t.type = type;
  t.offered_qos_profiles = "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n";
  t.type_description_hash = "RIHS01_" + std::string(64, 'a');
  return t;
}

inline std::string definition_for(const std::string& type) {
  return "# definition of " + type + "\nint32 x\n";
}

/// Messages on three topics with varied sizes (including empty payloads), times increasing.
inline std::vector<SyntheticMessage> synthetic_messages(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<std::string> topics = {"/imu", "/lidar", "/odom"};
  std::vector<SyntheticMessage> out;
  int64_t t = 1'700'000'000'000'000'000;
  for (size_t i = 0; i < n; ++i) {
    SyntheticMessage m;
    m.topic = topics[i % topics.size()];
    t += 1 + static_cast<int64_t>(rng() % 5'000'000);
    m.log_time_ns = t;
    m.publish_time_ns = t - static_cast<int64_t>(rng() % 1000);
    const size_t size = (i % 17 == 0) ? 0 : 4 + rng() % (m.topic == "/lidar" ? 3000 : 300);
    m.data.resize(size);
    for (auto& b : m.data) b = static_cast<uint8_t>(rng() % 7);  // compressible
    out.push_back(std::move(m));
  }
  return out;
}

inline void write_file(const std::string& path, const std::vector<SyntheticMessage>& msgs,
                       const McapWriteOptions& options) {
  McapWriter w(path, options);
  w.add_topic(make_topic("/imu", "sensor_msgs/msg/Imu"), definition_for("sensor_msgs/msg/Imu"));
  w.add_topic(make_topic("/lidar", "livox_ros_driver2/msg/CustomMsg"),
              definition_for("livox_ros_driver2/msg/CustomMsg"));
  w.add_topic(make_topic("/odom", "nav_msgs/msg/Odometry"),
              definition_for("nav_msgs/msg/Odometry"));
  for (const auto& m : msgs) w.write(m.topic, m.log_time_ns, m.publish_time_ns, m.data);
  w.close();
}

inline std::vector<SyntheticMessage> read_all(BagReader& r) {
  std::vector<SyntheticMessage> out;
  BagMessageView v;
  while (r.next(v)) {
    out.push_back({v.topic->name, v.log_time_ns, v.publish_time_ns,
                   std::vector<uint8_t>(v.data.begin(), v.data.end())});
  }
  return out;
}

inline std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline bool operator==(const SyntheticMessage& a, const SyntheticMessage& b) {
  return a.topic == b.topic && a.log_time_ns == b.log_time_ns &&
         a.publish_time_ns == b.publish_time_ns && a.data == b.data;
}

}  // namespace frlio::io::test
