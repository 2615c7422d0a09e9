// Scan assembly and preprocessing cost per Mid-360 scan (10 packets × 2000 points = 200 k pts/s).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/input/preprocessor.hpp"
#include "core/input/scan_accumulator.hpp"
#include "core/input/voxel_downsample.hpp"

namespace {

using frlio::core::LidarPacket;
using frlio::core::LidarPoint;

constexpr int kPointsPerPacket = 2000;
constexpr int64_t kPacketNs = 10'000'000;

/// Points on the walls of a 6 × 6 × 12 m room seen from its centre, 5 µs apart.
LidarPacket room_packet(int64_t t0, int k, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LidarPacket p;
  p.stamp_ns = t0 + k * kPacketNs;
  p.points.resize(kPointsPerPacket);
  for (int i = 0; i < kPointsPerPacket; ++i) {
    const double az = M_PI * u(rng), el = 0.5 * u(rng);
    const double dx = std::cos(el) * std::cos(az), dy = std::cos(el) * std::sin(az),
                 dz = std::sin(el);
    const double r =
        std::min({3.0 / std::max(std::abs(dx), 1e-6), 3.0 / std::max(std::abs(dy), 1e-6),
                  6.0 / std::max(std::abs(dz), 1e-6)});
    LidarPoint& q = p.points[static_cast<size_t>(i)];
    q.x_m = static_cast<float>(r * dx);
    q.y_m = static_cast<float>(r * dy);
    q.z_m = static_cast<float>(r * dz);
    q.t_ns = p.stamp_ns + i * (kPacketNs / kPointsPerPacket);
    q.line = static_cast<uint8_t>(i % 4);
    q.tag = (i % 50 == 0) ? 0x20 : 0x00;
  }
  return p;
}

void BM_AccumulateScan(benchmark::State& state) {
  std::mt19937 rng(1);
  std::vector<LidarPacket> packets;
  for (int k = 0; k < 100; ++k) packets.push_back(room_packet(1'700'000'000'000'000'000LL, k, rng));
  std::vector<frlio::core::AssembledScan> out;
  for (auto _ : state) {
    frlio::core::ScanAccumulator acc;
    out.clear();
    for (const auto& p : packets) acc.add(p, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 10);  // scans
  state.SetLabel("items = scans of 20k points");
}
BENCHMARK(BM_AccumulateScan)->Unit(benchmark::kMillisecond);

frlio::core::LidarScan one_scan() {
  std::mt19937 rng(2);
  frlio::core::ScanAccumulator acc;
  std::vector<frlio::core::AssembledScan> out;
  for (int k = 0; k < 10; ++k) acc.add(room_packet(1'700'000'000'000'000'000LL, k, rng), out);
  return out.at(0).scan;
}

void BM_Preprocess(benchmark::State& state) {
  const frlio::core::LidarScan scan = one_scan();
  frlio::core::PreprocessParams params;
  params.point_filter_num = 2;
  params.blind_m = 0.4;
  params.voxel_size_m = static_cast<double>(state.range(0)) / 100.0;
  const frlio::core::Preprocessor pre(params);
  frlio::core::LidarScan out;
  for (auto _ : state) {
    const auto st = pre.process(scan, out);
    benchmark::DoNotOptimize(st.output);
  }
  state.counters["points_out"] = static_cast<double>(out.points.size());
}
BENCHMARK(BM_Preprocess)->Arg(0)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_VoxelDownsample(benchmark::State& state) {
  const frlio::core::LidarScan scan = one_scan();
  for (auto _ : state) {
    auto out = frlio::core::voxel_downsample(scan.points, 0.2,
                                             static_cast<frlio::core::VoxelMode>(state.range(0)));
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_VoxelDownsample)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
