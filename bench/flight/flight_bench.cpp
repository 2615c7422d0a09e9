// The IMU thread's per-sample work: ForwardPropagator::on_imu (propagate state and covariance,
// build the output with its covariances, filter) in both modes, with warm caches and with the
// caches flushed between samples (the IMU thread sleeps 5 ms between samples while other threads
// run). Only on_imu is timed; the CPU column is the one to read (pausing costs wall time).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "core/imu_model.hpp"
#include "core/nav_state.hpp"
#include "flight/forward_propagator.hpp"

namespace {

using namespace frlio;

constexpr int64_t kPeriodNs = 5'000'000;  // 200 Hz

core::ImuSample sample_at(int64_t k) {
  core::ImuSample s;
  s.t_ns = k * kPeriodNs;
  s.gyro_rad_s = {0.01, -0.02, 0.03};
  s.acc_raw = {0.1, 0.05, 9.81};
  return s;
}

core::AccelNormaliser normaliser() {
  return core::AccelNormaliser::from_static_mean(9.81, core::AccelerationUnit::kMetersPerSecond2,
                                                 9.80665, true);
}

flight::ForwardPropagator anchored(flight::PropagationMode mode) {
  flight::FlightParams params;
  params.propagation = mode;
  flight::ForwardPropagator prop(params, core::ImuNoiseParams{});
  core::NavState anchor;
  anchor.t_ns = 0;
  const core::StateMatrix P = core::StateMatrix::Identity() * 1e-4;
  prop.set_anchor(anchor, P, normaliser());
  return prop;
}

void run(benchmark::State& state, flight::PropagationMode mode, bool flush_caches) {
  flight::ForwardPropagator prop = anchored(mode);
  std::vector<char> evict(flush_caches ? 8 << 20 : 0);  // larger than L2 (and this VM's L3 share)
  int64_t k = 1;
  for (auto _ : state) {
    // Off the timed path, as in the runtime (the IMU thread applies anchors between samples): a
    // new anchor every 20 samples (10 Hz scans), and the cache flush.
    if (flush_caches || k % 20 == 0) {
      state.PauseTiming();
      if (k % 20 == 0) {
        core::NavState anchor;
        anchor.t_ns = (k - 1) * kPeriodNs;
        prop.set_anchor(anchor, core::StateMatrix::Identity() * 1e-4, normaliser());
      }
      for (std::size_t i = 0; i < evict.size(); i += 64) evict[i] = static_cast<char>(evict[i] + 1);
      benchmark::ClobberMemory();
      state.ResumeTiming();
    }
    auto out = prop.on_imu(sample_at(k++));
    benchmark::DoNotOptimize(out);
  }
}

void BM_OnImuIntegrated(benchmark::State& s) {
  run(s, flight::PropagationMode::kIntegrated, false);
}
void BM_OnImuIntegratedColdCache(benchmark::State& s) {
  run(s, flight::PropagationMode::kIntegrated, true);
}
void BM_OnImuSingleStep(benchmark::State& s) {
  run(s, flight::PropagationMode::kSingleStep, false);
}
void BM_OnImuSingleStepColdCache(benchmark::State& s) {
  run(s, flight::PropagationMode::kSingleStep, true);
}
BENCHMARK(BM_OnImuIntegrated);
BENCHMARK(BM_OnImuIntegratedColdCache);
BENCHMARK(BM_OnImuSingleStep);
BENCHMARK(BM_OnImuSingleStepColdCache);

}  // namespace

BENCHMARK_MAIN();
