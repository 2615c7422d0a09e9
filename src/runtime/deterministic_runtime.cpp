// DeterministicRuntime: anchors released by sensor time + modelled latency.
#include "runtime/deterministic_runtime.hpp"

#include <algorithm>

#include "runtime/flight_runtime.hpp"
#include "runtime/scan_outputs.hpp"

namespace frlio::runtime {

DeterministicRuntime::DeterministicRuntime(const pipeline::PipelineParams& pipeline_params,
                                           const RuntimeParams& params, OutputSink& sink)
    : params_(params),
      sink_(sink),
      pipeline_(std::make_unique<pipeline::LioPipeline>(pipeline_params)),
      propagator_(params.flight, pipeline_params.estimator.imu_noise),
      path_(params.path_rate_hz, params.path_max_poses),
      start_wall_ns_(wall_now_ns()) {
  pipeline_->set_scan_observer([this](const pipeline::ScanOutput& scan) { on_scan(scan); });
}

DeterministicRuntime::~DeterministicRuntime() = default;

void DeterministicRuntime::push_imu(const core::ImuSample& sample) {
  ++imu_samples_;
  newest_imu_ns_ = std::max(newest_imu_ns_, sample.t_ns);
  pipeline_->add_imu(sample);  // may process scans → on_scan queues their anchors
  if (params_.mode != OutputMode::kImuRate) return;
  while (!pending_.empty() && pending_.front().available_ns <= sample.t_ns) {
    const AnchorMessage& a = pending_.front().anchor;
    propagator_.set_anchor(a.state, a.covariance, a.normaliser, a.degraded);
    pending_.pop_front();
  }
  if (propagator_.has_anchor()) ++imu_after_anchor_;
  if (auto out = propagator_.on_imu(sample)) publish(*out);
}

void DeterministicRuntime::push_lidar(const core::LidarPacket& packet) {
  pipeline_->add_lidar(packet);
}

void DeterministicRuntime::finish() {
  pipeline_->finish();
  wall_s_ = (wall_now_ns() - start_wall_ns_) * 1e-9;
}

void DeterministicRuntime::publish(const flight::FlightOutput& out) {
  sink_.on_odometry(out, 0);  // no wall-clock arrival: sensor time only
  ++outputs_;
  // The path is sampled by sensor time here (the threaded runtime samples by wall time).
  if (path_.offer(PathPose{out.t_ns, out.p_w_i, out.q_w_i})) {
    path_snapshot_.assign(path_.poses().begin(), path_.poses().end());
    sink_.on_path(path_snapshot_);
    ++paths_;
  }
}

void DeterministicRuntime::on_scan(const pipeline::ScanOutput& scan) {
  const double processing_us = scan.preprocess_ms * 1e3 + scan.result.timings.total_us;
  scan_total_.record_ns(static_cast<int64_t>(processing_us * 1e3));
  if (scan_has_state(scan)) {
    if (params_.mode == OutputMode::kImuRate) {
      // A prediction-only scan is not handed over: the flight layer goes on dead-reckoning.
      if (scan_is_correction(scan)) {
        const int64_t latency_ns = params_.use_measured_latency
                                       ? static_cast<int64_t>(processing_us * 1e3)
                                       : params_.modelled_latency_ns;
        const int64_t ready_ns = std::max(scan.end_ns, newest_imu_ns_) + latency_ns;
        pending_.push_back(PendingAnchor{
            ready_ns, make_anchor(scan, pipeline_->estimator().accel_normaliser(), 0)});
      }
    } else {
      publish(baseline_output(scan));
    }
  }
  sink_.on_scan(scan);
}

RunReport DeterministicRuntime::report() const {
  RunReport r;
  r.threaded = false;
  r.imu_samples = imu_samples_;
  r.imu_after_first_anchor = imu_after_anchor_;
  r.outputs = outputs_;
  r.missed = params_.mode == OutputMode::kImuRate && imu_after_anchor_ > outputs_
                 ? imu_after_anchor_ - outputs_
                 : 0;
  r.paths_published = paths_;
  r.scan_total = scan_total_.summary();
  r.propagator = propagator_.counters();
  r.resets = propagator_.reset_counter();
  r.pipeline = pipeline_->stats();
  r.wall_s = wall_s_;
  r.peak_rss_kb = peak_rss_kb();
  return r;
}

}  // namespace frlio::runtime
