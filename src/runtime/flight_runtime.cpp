// FlightRuntime: the IMU, mapping and path threads.
#include "runtime/flight_runtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstring>

namespace frlio::runtime {

int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

FlightRuntime::FlightRuntime(const pipeline::PipelineParams& pipeline_params,
                             const RuntimeParams& params, OutputSink& sink)
    : params_(params),
      sink_(sink),
      pipeline_(std::make_unique<pipeline::LioPipeline>(pipeline_params)),
      propagator_(params.flight, pipeline_params.estimator.imu_noise),
      imu_queue_(params.imu_queue_capacity),
      mapping_queue_(params.mapping_queue_capacity),
      // The path thread's wall-clock tick sets the rate; the builder only refuses poses closer than
      // half a period, so tick jitter never skips a tick (at the full period it skipped ~40 %).
      path_(2.0 * params.path_rate_hz, params.path_max_poses) {
  pipeline_->set_scan_observer([this](const pipeline::ScanOutput& scan) { on_scan(scan); });
  imu_to_publish_.reserve(1 << 16);
  publish_interval_.reserve(1 << 16);
}

FlightRuntime::~FlightRuntime() {
  stop();
}

void FlightRuntime::start() {
  if (running_.exchange(true)) return;
  start_wall_ns_ = wall_now_ns();
  mapping_thread_ = std::thread([this] { mapping_loop(); });
  path_thread_ = std::thread([this] { path_loop(); });
  imu_thread_ = std::thread([this] {
    configure_imu_thread();
    imu_loop();
  });
}

void FlightRuntime::push_imu(const core::ImuSample& sample) {
  imu_queue_.push(TimedImu{sample, wall_now_ns()});
}

void FlightRuntime::push_lidar(core::LidarPacket packet) {
  mapping_queue_.push(MappingMessage{std::move(packet)});
}

void FlightRuntime::stop() {
  if (!running_.load()) return;
  imu_queue_.close();
  if (imu_thread_.joinable()) imu_thread_.join();  // drains the IMU queue into mapping
  mapping_queue_.close();
  if (mapping_thread_.joinable()) mapping_thread_.join();
  running_.store(false);
  if (path_thread_.joinable()) path_thread_.join();
  wall_s_ = (wall_now_ns() - start_wall_ns_) * 1e-9;
}

void FlightRuntime::configure_imu_thread() {
  if (params_.imu_thread_cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(params_.imu_thread_cpu, &set);
    pinned_ = pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
    if (!pinned_) notes_ += "CPU pinning refused; ";
  }
  if (params_.imu_thread_fifo) {
    sched_param sp{};
    sp.sched_priority = sched_get_priority_min(SCHED_FIFO) + 10;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    fifo_ = rc == 0;
    if (!fifo_) notes_ += std::string("SCHED_FIFO not permitted (") + std::strerror(rc) + "); ";
  }
}

void FlightRuntime::imu_loop() {
  uint64_t anchor_version = 0;
  while (true) {
    std::optional<TimedImu> item = imu_queue_.pop_for(std::chrono::milliseconds(50));
    if (!item) {
      if (imu_queue_.closed_and_empty()) break;
      continue;
    }
    mapping_queue_.push(MappingMessage{item->sample});
    if (params_.mode != OutputMode::kImuRate) continue;
    if (auto anchor = anchors_.take_if_newer(anchor_version)) {
      propagator_.set_anchor(anchor->state, anchor->covariance, anchor->normaliser);
      anchor_handover_.record_ns(wall_now_ns() - anchor->ready_wall_ns);
    }
    if (propagator_.has_anchor()) ++imu_after_anchor_;
    std::optional<flight::FlightOutput> out = propagator_.on_imu(item->sample);
    if (!out) continue;
    sink_.on_odometry(*out);
    const int64_t now = wall_now_ns();
    imu_to_publish_.record_ns(now - item->arrival_wall_ns);
    if (last_publish_wall_ns_ != 0) publish_interval_.record_ns(now - last_publish_wall_ns_);
    last_publish_wall_ns_ = now;
    ++outputs_;
    std::lock_guard<std::mutex> lock(latest_mutex_);
    latest_pose_ = PathPose{out->t_ns, out->p_w_i, out->q_w_i};
  }
  imu_done_.store(true);
}

void FlightRuntime::mapping_loop() {
  while (true) {
    std::optional<MappingMessage> msg = mapping_queue_.pop_for(std::chrono::milliseconds(50));
    if (!msg) {
      if (mapping_queue_.closed_and_empty()) break;
      continue;
    }
    if (auto* imu = std::get_if<core::ImuSample>(&*msg)) {
      pipeline_->add_imu(*imu);
    } else {
      pipeline_->add_lidar(std::get<core::LidarPacket>(*msg));
    }
  }
  pipeline_->finish();
}

void FlightRuntime::on_scan(const pipeline::ScanOutput& scan) {
  // Mapping thread, inside LioPipeline: hand the anchor over, then the slower sinks.
  scan_total_.record_ns(
      static_cast<int64_t>((scan.preprocess_ms * 1e3 + scan.result.timings.total_us) * 1e3));
  if (scan_has_state(scan)) {
    if (params_.mode == OutputMode::kImuRate) {
      anchors_.publish(AnchorMessage{scan.result.state, scan.result.covariance,
                                     pipeline_->estimator().accel_normaliser(), wall_now_ns()});
    } else {
      const flight::FlightOutput out = baseline_output(scan);
      sink_.on_odometry(out);
      const int64_t now = wall_now_ns();
      if (last_publish_wall_ns_ != 0) publish_interval_.record_ns(now - last_publish_wall_ns_);
      last_publish_wall_ns_ = now;
      ++outputs_;
      std::lock_guard<std::mutex> lock(latest_mutex_);
      latest_pose_ = PathPose{out.t_ns, out.p_w_i, out.q_w_i};
    }
  }
  sink_.on_scan(scan);
}

void FlightRuntime::path_loop() {
  const auto period = std::chrono::nanoseconds(
      params_.path_rate_hz > 0 ? static_cast<int64_t>(1e9 / params_.path_rate_hz) : 100'000'000);
  auto next = std::chrono::steady_clock::now() + period;
  std::vector<PathPose> snapshot;
  while (running_.load()) {
    std::this_thread::sleep_until(next);
    next += period;
    std::optional<PathPose> pose;
    {
      std::lock_guard<std::mutex> lock(latest_mutex_);
      pose = latest_pose_;
    }
    if (pose && path_.offer(*pose)) {
      snapshot.assign(path_.poses().begin(), path_.poses().end());
      sink_.on_path(snapshot);
      ++paths_;
    }
  }
}

RunReport FlightRuntime::report() const {
  RunReport r;
  r.threaded = true;
  r.imu_samples = imu_queue_.pushed();
  r.imu_after_first_anchor = imu_after_anchor_;
  r.outputs = outputs_;
  r.missed = params_.mode == OutputMode::kImuRate && imu_after_anchor_ > outputs_
                 ? imu_after_anchor_ - outputs_
                 : 0;
  r.imu_queue_dropped = imu_queue_.dropped();
  r.mapping_queue_dropped = mapping_queue_.dropped();
  r.paths_published = paths_;
  r.imu_to_publish = imu_to_publish_.summary();
  r.publish_interval = publish_interval_.summary();
  r.anchor_handover = anchor_handover_.summary();
  r.scan_total = scan_total_.summary();
  r.propagator = propagator_.counters();
  r.pipeline = pipeline_->stats();
  r.wall_s = wall_s_;
  r.peak_rss_kb = peak_rss_kb();
  r.imu_thread_pinned = pinned_;
  r.imu_thread_fifo = fifo_;
  r.notes = notes_;
  return r;
}

}  // namespace frlio::runtime
