// Benchmarks: one IMU propagation step with covariance, and whole scans (deskew, registration,
// map upkeep) on the synthetic room at Mid-360-like point counts.
#include <benchmark/benchmark.h>

#include "core/estimator.hpp"
#include "core/imu_model.hpp"
#include "core/so3.hpp"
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

}  // namespace

BENCHMARK_MAIN();
