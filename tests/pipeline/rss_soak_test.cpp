// Soak (label `slow`; run by name: `ctest -R RssSoak` or the binary): a 10-minute simulated arena
// figure-eight streamed through LioPipeline with the default config. Resident memory must stay
// flat once the map has saturated: the map is bounded by the scene (voxel-downsampled insertion)
// and every per-scan buffer is reused. Also `frlio_bench_scan --duration 600 --rss-every 60`
// (bench/core) prints the same RSS series with timings.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "pipeline/config_bridge.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "sim/flight.hpp"
#include "sim_feed.hpp"

namespace frlio::pipeline {
namespace {

/// VmRSS of this process, MiB (0 if /proc is unavailable).
double rss_mib() {
  std::ifstream f("/proc/self/status");
  std::string key;
  double kib = 0;
  while (f >> key) {
    if (key == "VmRSS:") {
      f >> kib;
      return kib / 1024.0;
    }
    f.ignore(4096, '\n');
  }
  return 0;
}

TEST(RssSoak, TenMinuteFlightKeepsResidentMemoryFlatAfterTheMapSaturates) {
  constexpr double kDuration_s = 600.0;
  constexpr double kSampleEvery_s = 60.0;
  sim::FlightConfig c;
  c.scene = "arena";
  c.trajectory = "figure8";
  c.duration_s = kDuration_s;
  c.seed = 1;
  sim::FlightGenerator gen(c);  // 10 ms steps, bounded memory
  LioPipeline pl(pipeline_params(test::default_config()));
  int64_t updated = 0;
  size_t map_points = 0;
  pl.set_scan_observer([&](const ScanOutput& o) {
    if (o.result.status == core::ScanStatus::kOk || o.result.status == core::ScanStatus::kDegraded)
      ++updated;
    map_points = o.result.map_points;
  });
  std::vector<double> rss;  // one sample per minute of flight
  std::vector<size_t> map;
  sim::SimStep step;
  double next_sample_s = kSampleEvery_s;
  while (gen.next(step)) {
    // Within a 10 ms step: all IMU and LiDAR in receive order.
    size_t i = 0, l = 0;
    while (i < step.imu.size() || l < step.lidar.size()) {
      const bool take_imu =
          l >= step.lidar.size() ||
          (i < step.imu.size() && step.imu[i].receive_ns <= step.lidar[l].receive_ns);
      if (take_imu) {
        pl.add_imu(step.imu[i++].msg);
      } else {
        pl.add_lidar(step.lidar[l++].msg.packet);
      }
    }
    const double t_s = 1e-9 * static_cast<double>(step.step_start_ns - gen.truth().start_ns());
    if (t_s >= next_sample_s) {
      rss.push_back(rss_mib());
      map.push_back(map_points);
      std::printf("t = %4.0f s: RSS %6.1f MiB, map %zu points, %lld scans updated\n", t_s,
                  rss.back(), map_points, static_cast<long long>(updated));
      next_sample_s += kSampleEvery_s;
    }
  }
  pl.finish();
  ASSERT_GE(rss.size(), 9u);
  ASSERT_GT(rss.front(), 0.0) << "no /proc/self/status";
  EXPECT_GT(updated, static_cast<int64_t>(0.95 * kDuration_s * 10));
  // The figure-eight has covered the arena after the first lap; from minute 2 on RSS may move
  // only by allocator noise.
  const double growth_mib = rss.back() - rss[1];
  RecordProperty("rss_growth_after_2min_mib", std::to_string(growth_mib));
  std::printf("RSS minute 2 -> end: %.1f -> %.1f MiB (%+.1f MiB)\n", rss[1], rss.back(),
              growth_mib);
  EXPECT_LT(growth_mib, 5.0);
}

}  // namespace
}  // namespace frlio::pipeline
