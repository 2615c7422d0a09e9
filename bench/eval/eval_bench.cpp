// evaluate() on a synthetic 60 s flight: 200 Hz estimate (pose + filtered/raw velocity),
// 100 Hz mocap, one dropout window. Target: well under 1 s per evaluation (docs/results/eval.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "eval/evaluate.hpp"
#include "eval/report.hpp"

namespace {

using frlio::eval::Estimate;
using frlio::eval::GroundTruth;
using frlio::eval::PoseSample;

PoseSample flight(double t) {
  const Eigen::Vector3d p(1.5 * std::sin(0.8 * t), 0.8 * std::sin(1.6 * t),
                          1.0 + 0.2 * std::sin(0.5 * t));
  return {static_cast<int64_t>(std::llround(t * 1e9)), p,
          Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()))};
}

struct Data {
  GroundTruth gt;
  Estimate est;
};

Data make_data(double duration_s) {
  Data d;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int k = 0; k <= static_cast<int>(duration_s * 100); ++k)
    d.gt.poses.push_back(flight(k * 0.01));
  d.est.label = "bench";
  for (int k = 0; k < static_cast<int>(duration_s * 200); ++k) {
    PoseSample p = flight(k * 0.005);
    p.p_w_b += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    d.est.poses.push_back(p);
    const Eigen::Vector3d v(noise(rng), noise(rng), noise(rng));
    d.est.velocity.push_back({p.t_ns, v});
    d.est.velocity_raw.push_back({p.t_ns, 3.0 * v});
  }
  return d;
}

void BM_Evaluate60s200Hz(benchmark::State& state) {
  const Data d = make_data(60.0);
  frlio::eval::EvalConfig config;
  config.rpe_deltas_s = {1.0};
  frlio::eval::DropoutOptions dropout;
  dropout.window = {30'000'000'000LL, 31'500'000'000LL};
  config.dropouts.push_back(dropout);
  for (auto _ : state) {
    const auto report = frlio::eval::evaluate(d.gt, std::span<const Estimate>(&d.est, 1), config);
    benchmark::DoNotOptimize(report.estimates.front().ate.translation_m.rmse);
  }
  state.counters["est_poses"] = static_cast<double>(d.est.poses.size());
}
BENCHMARK(BM_Evaluate60s200Hz)->Unit(benchmark::kMillisecond);

void BM_EvaluateAndWriteJsonMarkdown(benchmark::State& state) {
  const Data d = make_data(60.0);
  frlio::eval::OutputOptions out;
  out.dir = "/tmp/frlio_eval_bench_out";
  out.plots = false;
  for (auto _ : state) {
    const auto report = frlio::eval::evaluate_and_write(d.gt, std::span<const Estimate>(&d.est, 1),
                                                        frlio::eval::EvalConfig{}, out);
    benchmark::DoNotOptimize(report.estimates.size());
  }
}
BENCHMARK(BM_EvaluateAndWriteJsonMarkdown)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
