// Throughput of the codec on flight-sized messages: Imu (200 Hz), Odometry, a Livox CustomMsg
// of 20000 points (one Mid-360 10 Hz frame), a 20000-point PointCloud2 and their conversions.
#include <benchmark/benchmark.h>

#include <cmath>

#include "io/codec/cdr.hpp"
#include "io/codec/ros1.hpp"
#include "io/codec/sensor_conversions.hpp"

namespace {

using namespace frlio::io;

constexpr int kPoints = 20000;

msg::CustomMsg make_custom() {
  msg::CustomMsg m;
  m.header = {{1700000000, 0}, "livox_frame"};
  m.timebase = 1700000000000000000ull;
  m.point_num = kPoints;
  for (int i = 0; i < kPoints; ++i) {
    m.points.push_back({static_cast<uint32_t>(i * 5000), std::sin(i * 0.01f) * 10.f,
                        std::cos(i * 0.01f) * 10.f, 0.01f * (i % 300), static_cast<uint8_t>(i),
                        0x10, static_cast<uint8_t>(i % 4)});
  }
  return m;
}

msg::PointCloud2 make_cloud() {
  std::vector<codec::XyziPoint> pts;
  std::vector<float> t;
  for (int i = 0; i < kPoints; ++i) {
    pts.push_back({std::sin(i * 0.01f) * 10.f, std::cos(i * 0.01f) * 10.f, 0.5f, float(i % 255)});
    t.push_back(i * 5e-6f);
  }
  return codec::build_point_cloud2({{1700000000, 0}, "lidar"}, pts, t);
}

void BM_ImuEncodeDecodeCdr(benchmark::State& st) {
  msg::Imu m;
  m.header.frame_id = "livox_frame";
  std::vector<uint8_t> buf;
  msg::Imu back;
  for (auto _ : st) {
    codec::encode_cdr(m, buf);
    benchmark::DoNotOptimize(codec::decode_cdr(buf, back));
  }
}
BENCHMARK(BM_ImuEncodeDecodeCdr);

void BM_OdometryEncodeCdr(benchmark::State& st) {
  msg::Odometry m;
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  std::vector<uint8_t> buf;
  for (auto _ : st) {
    codec::encode_cdr(m, buf);
    benchmark::DoNotOptimize(buf.data());
  }
}
BENCHMARK(BM_OdometryEncodeCdr);

void BM_CustomMsgDecodeCdr(benchmark::State& st) {
  const std::vector<uint8_t> buf = codec::encode_cdr(make_custom());
  msg::CustomMsg back;
  for (auto _ : st) benchmark::DoNotOptimize(codec::decode_cdr(buf, back));
  st.SetBytesProcessed(int64_t(st.iterations()) * int64_t(buf.size()));
}
BENCHMARK(BM_CustomMsgDecodeCdr)->Unit(benchmark::kMicrosecond);

void BM_CustomMsgTranscodeRos1(benchmark::State& st) {
  const std::vector<uint8_t> buf = codec::encode_ros1(make_custom());
  for (auto _ : st) {
    benchmark::DoNotOptimize(codec::transcode_ros1_to_cdr("livox_ros_driver/CustomMsg", buf));
  }
  st.SetBytesProcessed(int64_t(st.iterations()) * int64_t(buf.size()));
}
BENCHMARK(BM_CustomMsgTranscodeRos1)->Unit(benchmark::kMicrosecond);

void BM_CustomMsgToLidarPacket(benchmark::State& st) {
  const msg::CustomMsg m = make_custom();
  for (auto _ : st) benchmark::DoNotOptimize(codec::to_lidar_packet(m));
  st.SetItemsProcessed(int64_t(st.iterations()) * kPoints);
}
BENCHMARK(BM_CustomMsgToLidarPacket)->Unit(benchmark::kMicrosecond);

void BM_PointCloud2DecodeAndConvert(benchmark::State& st) {
  const std::vector<uint8_t> buf = codec::encode_cdr(make_cloud());
  msg::PointCloud2 cloud;
  for (auto _ : st) {
    (void)codec::decode_cdr(buf, cloud);
    benchmark::DoNotOptimize(codec::to_lidar_packet(cloud));
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * kPoints);
}
BENCHMARK(BM_PointCloud2DecodeAndConvert)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
