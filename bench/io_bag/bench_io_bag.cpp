// Bench CLI: a synthetic Mid-360-sized bag (100 Hz CustomMsg of ~2000 points ≈ 40 KB CDR each,
// 200 Hz Imu) written and read back through create_bag/open_bag for db3, MCAP and MCAP+zstd.
// Usage: frlio_bench_io_bag [--seconds 60] [--dir /tmp/frlio_bench_io_bag] [--keep] [--no-touch]
// [--repeat 3]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/msg/imu.hpp"
#include "io/msg/livox.hpp"

namespace {

namespace fs = std::filesystem;
using namespace frlio::io;
using Clock = std::chrono::steady_clock;

struct Payloads {
  std::vector<std::vector<uint8_t>> scans;  ///< a few distinct scans, reused round-robin
  std::vector<std::vector<uint8_t>> imus;
};

/// Scans shaped like a Mid-360 packet stream: a rosette-like pattern with smooth ranges, so
/// zstd sees realistic (not random, not constant) data.
Payloads make_payloads() {
  Payloads p;
  uint32_t rng = 12345;
  auto next = [&rng] {
    rng = rng * 1664525u + 1013904223u;
    return (rng >> 8) * (1.0f / 16777216.0f);
  };
  for (int s = 0; s < 8; ++s) {
    msg::CustomMsg m;
    m.header.frame_id = "livox_frame";
    m.lidar_id = 0;
    for (int i = 0; i < 2000; ++i) {
      const float a = 0.0031f * float(i + s * 2000);
      const float r = 5.0f + 3.0f * std::sin(a * 7.0f) + 0.02f * next();
      m.points.push_back(msg::CustomPoint{uint32_t(i * 5000), r * std::cos(a),
                                          r * std::sin(a * 1.3f), 0.3f * r * std::sin(a * 0.7f),
                                          uint8_t(next() * 255), uint8_t(0x10), uint8_t(i % 4)});
    }
    m.point_num = 2000;
    p.scans.push_back(codec::encode_cdr(m));
  }
  for (int s = 0; s < 8; ++s) {
    msg::Imu m;
    m.header.frame_id = "livox_frame";
    m.angular_velocity = {0.01 * next(), 0.01 * next(), 0.01 * next()};
    m.linear_acceleration = {0.01 * next(), 0.01 * next(), 1.0 + 0.01 * next()};
    p.imus.push_back(codec::encode_cdr(m));
  }
  return p;
}

struct Result {
  const char* name;
  double write_s = 0, read_s = 0, write_cpu_s = 0, read_cpu_s = 0;
  uint64_t payload_bytes = 0, file_bytes = 0, messages = 0, checksum = 0;
};

uint64_t dir_bytes(const std::string& dir) {
  uint64_t total = 0;
  for (const auto& e : fs::directory_iterator(dir)) total += e.file_size();
  return total;
}

Result run(const char* name, const BagWriteOptions& options, const std::string& dir, int seconds,
           const Payloads& p, bool touch, int repeat) {
  Result r{name};
  fs::remove_all(dir);
  const int64_t t0 = 1'700'000'000'000'000'000;
  const auto w0 = Clock::now();
  const std::clock_t wc0 = std::clock();
  {
    auto w = create_bag(dir, options);
    w->add_topic(TopicInfo{"/livox/lidar", "livox_ros_driver2/msg/CustomMsg", "cdr", "", "", 0},
                 codec::ros2msg_schema("livox_ros_driver2/msg/CustomMsg").value_or(""));
    w->add_topic(TopicInfo{"/livox/imu", "sensor_msgs/msg/Imu", "cdr", "", "", 0},
                 codec::ros2msg_schema("sensor_msgs/msg/Imu").value_or(""));
    for (int64_t k = 0; k < int64_t(seconds) * 200; ++k) {
      const int64_t t = t0 + k * 5'000'000;
      const auto& imu = p.imus[size_t(k) % p.imus.size()];
      w->write("/livox/imu", t, imu);
      r.payload_bytes += imu.size();
      ++r.messages;
      if (k % 2 == 0) {
        const auto& scan = p.scans[size_t(k / 2) % p.scans.size()];
        w->write("/livox/lidar", t + 1, scan);
        r.payload_bytes += scan.size();
        ++r.messages;
      }
    }
    w->close();
  }
  r.write_s = std::chrono::duration<double>(Clock::now() - w0).count();
  r.write_cpu_s = double(std::clock() - wc0) / CLOCKS_PER_SEC;
  r.file_bytes = dir_bytes(dir);

  // Best of `repeat` passes (the machine is shared): wall time and process CPU time.
  for (int pass = 0; pass < repeat; ++pass) {
    const auto r0 = Clock::now();
    const std::clock_t c0 = std::clock();
    auto reader = open_bag(dir);
    BagMessageView m;
    uint64_t read_bytes = 0, read_msgs = 0, checksum = 0;
    while (reader->next(m)) {
      // Touch every byte (8 at a time) so lazily mapped/decompressed data is really read.
      const uint8_t* d = m.data.data();
      size_t i = touch ? 0 : m.data.size();
      for (; i + 8 <= m.data.size(); i += 8) {
        uint64_t v;
        std::memcpy(&v, d + i, 8);
        checksum += v;
      }
      for (; i < m.data.size(); ++i) checksum += d[i];
      if (!touch && !m.data.empty()) checksum += d[0];
      read_bytes += m.data.size();
      ++read_msgs;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - r0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    r.read_s = pass == 0 ? wall : std::min(r.read_s, wall);
    r.read_cpu_s = pass == 0 ? cpu : std::min(r.read_cpu_s, cpu);
    if (read_bytes != r.payload_bytes || read_msgs != r.messages || !reader->issues().empty()) {
      std::fprintf(stderr,
                   "%s: read back %llu msgs / %llu bytes (expected %llu / %llu), %zu issues\n",
                   name, (unsigned long long)read_msgs, (unsigned long long)read_bytes,
                   (unsigned long long)r.messages, (unsigned long long)r.payload_bytes,
                   reader->issues().size());
    }
    r.checksum = checksum;
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 60;
  std::string dir = (fs::temp_directory_path() / "frlio_bench_io_bag").string();
  bool keep = false;
  bool touch = true;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--no-touch") {
      touch = false;  // iterate views only (measures the reader, not the consumer's memory reads)
    } else if (a == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--seconds N] [--dir DIR] [--keep] [--no-touch] [--repeat N]\n",
                   argv[0]);
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  const Payloads p = make_payloads();
  std::printf(
      "synthetic bag: %d s, 100 Hz CustomMsg (%zu B CDR) + 200 Hz Imu (%zu B CDR); "
      "reader %s every payload byte\n",
      seconds, p.scans[0].size(), p.imus[0].size(), touch ? "sums" : "does not touch");
  std::vector<Result> results;
  auto opts = [](BagFormat f, BagCompression c) {
    BagWriteOptions o;
    o.format = f;
    o.compression = c;
    o.distro = RosDistro::kJazzy;
    return o;
  };
  struct Case {
    const char* name;
    BagWriteOptions o;
  };
  for (const Case& c : {Case{"sqlite3 (db3)", opts(BagFormat::kSqlite3, BagCompression::kNone)},
                        Case{"mcap uncompressed", opts(BagFormat::kMcap, BagCompression::kNone)},
                        Case{"mcap zstd", opts(BagFormat::kMcap, BagCompression::kZstd)}}) {
    const std::string sub = dir + "/" +
                            (c.o.format == BagFormat::kSqlite3          ? "db3"
                             : c.o.compression == BagCompression::kZstd ? "zstd"
                                                                        : "mcap");
    fs::create_directories(dir);
    try {
      results.push_back(run(c.name, c.o, sub, seconds, p, touch, repeat));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", c.name, e.what());
      return 1;
    }
    if (!keep) fs::remove_all(sub);
  }
  if (!keep) fs::remove_all(dir);
  std::printf("read = best of %d passes; MB/s = payload MB / time; CPU = process CPU time\n",
              repeat);
  std::printf(
      "| storage | messages | payload MB | file MB | write s (CPU s) | write MB/s (per CPU s) "
      "| read s (CPU s) | read MB/s (per CPU s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Result& r : results) {
    const double mb = double(r.payload_bytes) / 1e6;
    std::printf(
        "| %s | %llu | %.1f | %.1f | %.2f (%.2f) | %.0f (%.0f) | %.2f (%.2f) | %.0f (%.0f) |\n",
        r.name, (unsigned long long)r.messages, mb, double(r.file_bytes) / 1e6, r.write_s,
        r.write_cpu_s, mb / r.write_s, mb / r.write_cpu_s, r.read_s, r.read_cpu_s, mb / r.read_s,
        mb / r.read_cpu_s);
  }
  for (const Result& r : results) {
    if (touch && r.checksum != results.front().checksum) {
      std::fprintf(stderr, "%s: data read back differs from %s\n", r.name, results.front().name);
      return 1;
    }
  }
  if (touch) std::printf("(all storages read back identical bytes)\n");
  return 0;
}
