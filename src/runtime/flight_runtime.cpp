// FlightRuntime: the IMU, mapping and path threads.
#include "runtime/flight_runtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstring>

namespace frlio::runtime {

namespace {
// Spin-wait hint: lets the sibling hyper-thread run and saves power while polling.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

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
  // 5.5 min at 200 Hz pre-allocated; longer runs add chunks (never a copy) on the IMU thread.
  imu_to_publish_.reserve(1 << 16);
  imu_wait_.reserve(1 << 16);
  imu_processing_.reserve(1 << 16);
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

void FlightRuntime::learn_arrival_schedule(int64_t arrival_wall_ns) {
  // Period: EMA of the arrival intervals (gaps longer than 3 periods ignored). Phase: the schedule
  // follows on-time (or early) arrivals but not a late one, so one late sample does not move the
  // next poll window off the following on-time sample; three late ones in a row re-lock it.
  if (last_arrival_wall_ns_ != 0) {
    const auto dt = static_cast<double>(arrival_wall_ns - last_arrival_wall_ns_);
    if (arrival_period_ns_ <= 0) {
      arrival_period_ns_ = dt;
    } else if (dt > 0 && dt < 3.0 * arrival_period_ns_) {
      arrival_period_ns_ += 0.05 * (dt - arrival_period_ns_);
    }
  }
  last_arrival_wall_ns_ = arrival_wall_ns;
  const int64_t predicted_ns = scheduled_arrival_ns_ + static_cast<int64_t>(arrival_period_ns_);
  if (scheduled_arrival_ns_ == 0 || arrival_wall_ns <= predicted_ns + params_.imu_spin_window_ns ||
      ++late_in_a_row_ >= 3) {
    scheduled_arrival_ns_ = arrival_wall_ns;
    late_in_a_row_ = 0;
  } else {
    scheduled_arrival_ns_ = predicted_ns;
  }
}

std::optional<FlightRuntime::TimedImu> FlightRuntime::next_imu() {
  constexpr auto kIdleWait = std::chrono::milliseconds(50);
  if (params_.imu_spin_window_ns <= 0 || arrival_period_ns_ <= 0) {
    return imu_queue_.pop_for(kIdleWait);
  }
  if (auto item = imu_queue_.try_pop()) return item;
  const int64_t due_ns = scheduled_arrival_ns_ + static_cast<int64_t>(arrival_period_ns_);
  const int64_t poll_from_ns = due_ns - params_.imu_spin_window_ns;
  const int64_t now_ns = wall_now_ns();
  if (now_ns < poll_from_ns) {
    // Early samples still wake us (the blocking path); otherwise we wake shortly before `due`.
    if (auto item = imu_queue_.pop_for(std::chrono::microseconds((poll_from_ns - now_ns) / 1000)))
      return item;
  }
  const int64_t poll_until_ns = due_ns + params_.imu_spin_window_ns;
  while (wall_now_ns() < poll_until_ns) {
    if (imu_queue_.maybe_has_items()) {
      if (auto item = imu_queue_.try_pop()) {
        ++polled_;
        return item;
      }
    }
    cpu_relax();
  }
  return imu_queue_.pop_for(kIdleWait);  // late or missing sample: block again
}

void FlightRuntime::imu_loop() {
  uint64_t anchor_version = 0;
  while (true) {
    std::optional<TimedImu> item = next_imu();
    if (!item) {
      if (imu_queue_.closed_and_empty()) break;
      continue;
    }
    learn_arrival_schedule(item->arrival_wall_ns);
    if (params_.mode != OutputMode::kImuRate) {
      mapping_queue_.push(MappingMessage{item->sample});
      continue;
    }
    const int64_t taken_wall_ns = wall_now_ns();
    imu_wait_.record_ns(taken_wall_ns - item->arrival_wall_ns);
    if (auto anchor = anchors_.take_if_newer(anchor_version)) {
      propagator_.set_anchor(anchor->state, anchor->covariance, anchor->normaliser);
      anchor_handover_.record_ns(wall_now_ns() - anchor->ready_wall_ns);
    }
    if (propagator_.has_anchor()) ++imu_after_anchor_;
    std::optional<flight::FlightOutput> out = propagator_.on_imu(item->sample);
    if (out) {
      sink_.on_odometry(*out);
      const int64_t now = wall_now_ns();
      imu_to_publish_.record_ns(now - item->arrival_wall_ns);
      imu_processing_.record_ns(now - taken_wall_ns);
      if (last_publish_wall_ns_ != 0) publish_interval_.record_ns(now - last_publish_wall_ns_);
      last_publish_wall_ns_ = now;
      ++outputs_;
    }
    // After publishing: the hand-over to mapping may wake that thread (a futex call), which the
    // output need not wait for; the anchor it produces is µs-insensitive.
    mapping_queue_.push(MappingMessage{item->sample});
    if (out) {
      std::lock_guard<std::mutex> lock(latest_mutex_);
      latest_pose_ = PathPose{out->t_ns, out->p_w_i, out->q_w_i};
    }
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
  r.imu_wait = imu_wait_.summary();
  r.imu_processing = imu_processing_.summary();
  r.publish_interval = publish_interval_.summary();
  r.anchor_handover = anchor_handover_.summary();
  r.scan_total = scan_total_.summary();
  r.propagator = propagator_.counters();
  r.resets = propagator_.reset_counter();
  r.pipeline = pipeline_->stats();
  r.wall_s = wall_s_;
  r.peak_rss_kb = peak_rss_kb();
  r.imu_thread_pinned = pinned_;
  r.imu_thread_fifo = fifo_;
  r.imu_polled = polled_;
  r.notes = notes_;
  return r;
}

}  // namespace frlio::runtime
