// Benchmarks: one IMU propagation step with covariance, and whole scans (deskew, registration,
// map upkeep) on the synthetic room at Mid-360-like point counts.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/estimator.hpp"
#include "core/imu_model.hpp"
#include "core/scan_trajectory.hpp"
#include "core/so3.hpp"
#include "core/voxel_filter.hpp"
#include "synthetic.hpp"

namespace {

using namespace frlio::core;

void BM_PropagateWithCovariance(benchmark::State& state) {
  NavState x;
  x.R_w_i = so3::exp(Eigen::Vector3d(0.1, 0.2, 0.3));
  StateMatrix P = StateMatrix::Identity() * 1e-3;
  ImuInput u;
  u.gyro_rad_s = {0.1, -0.2, 0.3};
  u.acc_m_s2 = {0.2, 0.1, 9.8};
  const ImuNoiseParams noise;
  for (auto _ : state) {
    propagate_with_covariance(x, P, u, 0.005, noise);
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_PropagateWithCovariance);

void BM_PropagateStateOnly(benchmark::State& state) {
  NavState x;
  ImuSample a, b;
  a.acc_raw = b.acc_raw = {0, 0, 1.0};
  b.t_ns = 5'000'000;
  const AccelNormaliser n =
      AccelNormaliser::from_static_mean(1.0, AccelerationUnit::kAuto, 9.80665, true);
  for (auto _ : state) {
    NavState y = propagate_state(x, a, b, n);
    benchmark::DoNotOptimize(y.p_w_i.data());
  }
}
BENCHMARK(BM_PropagateStateOnly);

// Whole scans: arg = points per 100 ms scan (Mid-360 ≈ 20 k/scan, ÷ point_filter_num).
void BM_ProcessScanRoom(benchmark::State& state) {
  test::SyntheticConfig cfg;
  cfg.points_per_scan = static_cast<int>(state.range(0));
  cfg.range_noise_m = 0.01;
  const auto traj = test::wobble_trajectory(1.2);
  const double duration = 8.0;
  const auto imu = test::make_imu(traj, duration + 0.2, cfg);
  std::vector<LidarScan> scans;
  for (int k = 0; (k + 1) * 0.1 <= duration; ++k)
    scans.push_back(test::make_scan(traj, k * 0.1, cfg, k));
  EstimatorParams p;
  p.det_range_m = 20.0;
  p.cube_side_length_m = 100.0;
  Estimator e(p);
  std::size_t ni = 0, ns = 0;
  ScanResult r;
  auto feed = [&] {
    const LidarScan& s = scans[ns++];
    while (ni < imu.size() && imu[ni].t_ns <= s.end_ns) e.add_imu(imu[ni++]);
    if (ni < imu.size()) e.add_imu(imu[ni++]);
    e.process_scan(s, r);
  };
  while (ns < 25) feed();  // init + map + warm-up
  double deskew = 0, update = 0, map = 0;
  int n = 0;
  for (auto _ : state) {
    if (ns >= scans.size()) {
      state.SkipWithError("ran out of scans");
      break;
    }
    feed();
    deskew += r.timings.deskew_us + r.timings.downsample_us;  // deskew + voxel filter, as before
    update += r.timings.update_us;
    map += r.timings.map_us;
    ++n;
  }
  if (n > 0) {
    state.counters["deskew_us"] = deskew / n;
    state.counters["update_us"] = update / n;
    state.counters["map_us"] = map / n;
    state.counters["effective"] = r.effective_points;
    state.counters["downsampled"] = r.downsampled_points;
  }
}
BENCHMARK(BM_ProcessScanRoom)->Arg(5000)->Arg(10000)->Iterations(50)->Unit(benchmark::kMillisecond);

// Deskew and the scan voxel filter alone on 10 000 points spread over 20 IMU intervals (the
// per-scan figures of frlio_bench_scan's deskew / downsample stages, without the rest).
struct PointsOverTrajectory {
  ScanTrajectory trajectory;
  NavState end;
  std::vector<LidarPoint> points;
  PointsOverTrajectory() {
    NavState x;
    x.R_i_l = so3::exp(Eigen::Vector3d(0.0, 0.0, 0.01));
    x.t_i_l = {-0.011, -0.02329, 0.04412};
    x.v_w = {1.0, 0.5, 0.0};
    ImuInput u;
    u.acc_m_s2 = {0.3, -0.2, 9.8};
    for (int k = 0; k < 20; ++k) {
      u.gyro_rad_s = Eigen::Vector3d(0.4, -0.3, 1.5 + 0.05 * k);
      trajectory.push(x, u);
      x = integrate(x, u, 0.005);
      x.t_ns += 5'000'000;
    }
    end = x;
    uint64_t h = 12345;
    for (int i = 0; i < 10000; ++i) {
      h = h * 6364136223846793005ULL + 1442695040888963407ULL;
      const double az = double(h >> 11) * 0x1.0p-53 * 2.0 * M_PI;
      const double r = 2.0 + 8.0 * double((h >> 20) & 1023) / 1023.0;
      LidarPoint p;
      p.x_m = static_cast<float>(r * std::cos(az));
      p.y_m = static_cast<float>(r * std::sin(az));
      p.z_m = static_cast<float>(0.3 * r * std::sin(3.0 * az));
      p.t_ns = int64_t{i} * 10'000;  // 10 µs apart over the 100 ms scan
      points.push_back(p);
    }
  }
};

void BM_DeskewToEnd(benchmark::State& state) {
  const PointsOverTrajectory d;
  std::vector<Eigen::Vector3f> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(deskew_to_end(d.points, d.trajectory, d.end, out));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(d.points.size()));
}
BENCHMARK(BM_DeskewToEnd)->Unit(benchmark::kMicrosecond);

void BM_VoxelFilter(benchmark::State& state) {
  const PointsOverTrajectory d;
  std::vector<Eigen::Vector3f> deskewed, out;
  deskew_to_end(d.points, d.trajectory, d.end, deskewed);
  VoxelFilter filter;
  for (auto _ : state) {
    filter.apply(deskewed, 0.5, out);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(deskewed.size()));
}
BENCHMARK(BM_VoxelFilter)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
