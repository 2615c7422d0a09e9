// MCAP read/write throughput on synthetic data shaped like the project's 60 s Mid-360 bag:
// 100 Hz livox CustomMsg packets of ~2000 points (~40 KB CDR) + 200 Hz IMU (316 B CDR).
//
//   frlio_bench_io_mcap [--seconds=60] [google-benchmark flags]
//
// MB/s counts message payload bytes (CDR incl. encapsulation header), 1 MB = 1e6 bytes. Reads run
// from the page cache (warm), one core; "read" = open + a zero-copy view of every message.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/mcap/mcap_reader.hpp"
#include "io/mcap/mcap_writer.hpp"

namespace {

using frlio::io::BagCompression;
using frlio::io::BagMessageView;
using frlio::io::McapReader;
using frlio::io::McapReadOptions;
using frlio::io::McapWriteOptions;
using frlio::io::McapWriter;
using frlio::io::TopicInfo;
namespace msg = frlio::io::msg;
namespace codec = frlio::io::codec;

struct Message {
  bool lidar = false;
  int64_t t_ns = 0;
  std::vector<uint8_t> cdr;
};

struct Dataset {
  std::vector<Message> messages;
  uint64_t payload_bytes = 0;
};

/// A rosette-like scan with range noise: realistic float entropy for the compressors.
Dataset make_dataset(double seconds) {
  Dataset d;
  std::mt19937 rng(42);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  const int64_t t0 = 1'700'000'000'000'000'000;
  const int imu_count = static_cast<int>(seconds * 200);
  for (int i = 0; i < imu_count; ++i) {
    const int64_t t = t0 + int64_t{i} * 5'000'000;
    msg::Imu imu;
    imu.header.stamp = msg::Time::from_ns(t);
    imu.header.frame_id = "livox_frame";
    imu.angular_velocity = {0.01 * std::sin(i * 0.01), 0.02, -0.01};
    imu.linear_acceleration = {0.01, -0.02, 1.0 + 0.001 * noise(rng)};
    d.messages.push_back({false, t, codec::encode_cdr(imu)});
    if (i % 2 == 0) {
      msg::CustomMsg lidar;
      lidar.header = imu.header;
      lidar.timebase = static_cast<uint64_t>(t);
      lidar.lidar_id = 0;
      for (int k = 0; k < 2000; ++k) {
        const float a = 0.0031f * static_cast<float>(k + i * 2000);
        const float r = 5.0f + 3.0f * std::sin(a * 7.0f) + noise(rng);
        msg::CustomPoint p;
        p.offset_time = static_cast<uint32_t>(k * 5000);
        p.x = r * std::cos(a);
        p.y = r * std::sin(a);
        p.z = 0.5f * std::sin(a * 3.0f) + noise(rng);
        p.reflectivity = static_cast<uint8_t>(rng() % 200);
        p.tag = 0x10;
        p.line = static_cast<uint8_t>(k % 4);
        lidar.points.push_back(p);
      }
      lidar.point_num = 2000;
      d.messages.push_back({true, t + 1000, codec::encode_cdr(lidar)});
    }
  }
  for (const auto& m : d.messages) d.payload_bytes += m.cdr.size();
  return d;
}

void write_file(const Dataset& d, const std::string& path, BagCompression c) {
  McapWriteOptions o;
  o.compression = c;
  McapWriter w(path, o);
  TopicInfo imu;
  imu.name = "/livox/imu";
  imu.type = "sensor_msgs/msg/Imu";
  TopicInfo lidar;
  lidar.name = "/livox/lidar";
  lidar.type = "livox_ros_driver2/msg/CustomMsg";
  w.add_topic(imu, *codec::ros2msg_schema(imu.type));
  w.add_topic(lidar, *codec::ros2msg_schema(lidar.type));
  for (const auto& m : d.messages) w.write(m.lidar ? lidar.name : imu.name, m.t_ns, m.cdr);
  w.close();
}

const char* name_of(BagCompression c) {
  return c == BagCompression::kNone ? "none" : c == BagCompression::kZstd ? "zstd" : "lz4";
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seconds=", 10) == 0) {
      seconds = std::stod(argv[i] + 10);
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());

  const Dataset data = make_dataset(seconds);
  const auto dir =
      std::filesystem::temp_directory_path() / ("frlio_bench_mcap_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto payload = static_cast<int64_t>(data.payload_bytes);

  for (BagCompression c : {BagCompression::kNone, BagCompression::kZstd, BagCompression::kLz4}) {
    const std::string path = (dir / (std::string(name_of(c)) + ".mcap")).string();
    benchmark::RegisterBenchmark((std::string("mcap_write/") + name_of(c)).c_str(),
                                 [&data, path, c, payload](benchmark::State& st) {
                                   for (auto _ : st) write_file(data, path, c);
                                   st.SetBytesProcessed(st.iterations() * payload);
                                   st.counters["file_MB"] =
                                       static_cast<double>(std::filesystem::file_size(path)) / 1e6;
                                 })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0)
        ->UseRealTime();
    for (bool verify : {true, false}) {
      benchmark::RegisterBenchmark(
          (std::string("mcap_read/") + name_of(c) + (verify ? "" : "/no_crc")).c_str(),
          [path, c, payload, verify, &data](benchmark::State& st) {
            if (!std::filesystem::exists(path)) write_file(data, path, c);
            McapReadOptions o;
            o.verify_crcs = verify;
            uint64_t sink = 0;
            for (auto _ : st) {
              auto r = McapReader::open(path, o);
              BagMessageView v;
              while (r->next(v)) sink += v.data.size() + v.data[v.data.size() - 1];
              if (!r->issues().empty()) st.SkipWithError(r->issues().front().problem.c_str());
            }
            benchmark::DoNotOptimize(sink);
            st.SetBytesProcessed(st.iterations() * payload);
          })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0)
          ->UseRealTime();
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove_all(dir);
  return 0;
}
