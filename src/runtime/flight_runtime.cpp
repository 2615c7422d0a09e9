// FlightRuntime: the IMU, mapping and path threads.
#include "runtime/flight_runtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstring>
#include <future>

#include "runtime/realtime_threads.hpp"

namespace frlio::runtime {

namespace {
constexpr int64_t kLatePollFactor = 4;  // poll until 4 windows after a sample is due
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
  imu_propagate_.reserve(1 << 16);
  imu_wait_polled_.reserve(1 << 16);
  imu_wait_blocked_.reserve(1 << 14);
  imu_sink_.reserve(1 << 16);
  publish_interval_.reserve(1 << 16);
  arrival_interval_.reserve(1 << 16);
}

FlightRuntime::~FlightRuntime() {
  stop();
}

void FlightRuntime::start() {
  if (running_.exchange(true)) return;
  start_wall_ns_ = wall_now_ns();
  if (params_.imu_thread.keep_cpu_awake) {
    if (params_.imu_thread.cpu < 0) {
      notes_ += "keep_cpu_awake needs the IMU thread's CPU (imu_thread.cpu): not kept awake; ";
    } else {
      keep_awake_ = std::make_unique<CpuKeepAwake>(params_.imu_thread.cpu);
      if (!keep_awake_->active()) {
        notes_ += "CPU " + std::to_string(params_.imu_thread.cpu) + " not kept awake (" +
                  keep_awake_->error() + "); ";
        keep_awake_.reset();
      }
    }
    kept_awake_ = keep_awake_ != nullptr;
  }
  mapping_thread_ = std::thread([this] { mapping_loop(); });
  path_thread_ = std::thread([this] { path_loop(); });
  // Wait until the IMU thread has set its scheduling, so imu_thread_setup() is known on return.
  std::promise<void> configured;
  std::future<void> configured_done = configured.get_future();
  imu_thread_ = std::thread([this, &configured] {
    configure_imu_thread();
    configured.set_value();
    imu_loop();
  });
  configured_done.wait();
}

std::string FlightRuntime::imu_thread_setup() const {
  std::string s = fifo_ ? "SCHED_FIFO priority " + std::to_string(fifo_priority_)
                        : std::string("normal scheduling");
  if (params_.imu_thread.cpu >= 0) {
    s += pinned_ ? ", pinned to CPU " + std::to_string(params_.imu_thread.cpu) : ", not pinned";
  }
  s += params_.imu_thread.spin_window_ns > 0
           ? ", polls from " + std::to_string(params_.imu_thread.spin_window_ns / 1000) +
                 " µs before each expected sample"
           : ", blocks between samples";
  if (kept_awake_) s += ", its CPU kept awake (SCHED_IDLE spinner)";
  if (!notes_.empty()) s += " (" + notes_.substr(0, notes_.size() - 2) + ")";
  return s;
}

void FlightRuntime::push_imu(const core::ImuSample& sample, int64_t arrival_wall_ns) {
  imu_queue_.push(TimedImu{sample, arrival_wall_ns});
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
  keep_awake_.reset();
  wall_s_ = (wall_now_ns() - start_wall_ns_) * 1e-9;
}

void FlightRuntime::configure_imu_thread() {
  if (params_.imu_thread.cpu >= 0) {
    pinned_ = pin_current_thread(params_.imu_thread.cpu);
    if (!pinned_) notes_ += "CPU pinning refused; ";
  }
  if (params_.imu_thread.fifo) {
    fifo_priority_ = fifo_priority(kImuThreadFifoAboveMin);
    const int rc = set_fifo(pthread_self(), fifo_priority_);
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
  if (scheduled_arrival_ns_ == 0 ||
      arrival_wall_ns <= predicted_ns + params_.imu_thread.spin_window_ns ||
      ++late_in_a_row_ >= 3) {
    scheduled_arrival_ns_ = arrival_wall_ns;
    late_in_a_row_ = 0;
  } else {
    scheduled_arrival_ns_ = predicted_ns;
  }
}

std::optional<FlightRuntime::TimedImu> FlightRuntime::next_imu() {
  constexpr auto kIdleWait = std::chrono::milliseconds(50);
  taken_by_polling_ = false;
  if (params_.imu_thread.spin_window_ns <= 0 || arrival_period_ns_ <= 0) {
    // Blocking: the mapping thread wakes us when it publishes an anchor (see on_scan), so the
    // re-integration runs between samples rather than on the next sample's latency path.
    std::optional<TimedImu> item = imu_queue_.pop_for(kIdleWait);
    if (!item && params_.mode == OutputMode::kImuRate && apply_new_anchor()) {
      ++anchors_while_waiting_;
    }
    return item;
  }
  if (auto item = imu_queue_.try_pop()) return item;
  const int64_t due_ns = scheduled_arrival_ns_ + static_cast<int64_t>(arrival_period_ns_);
  const int64_t poll_from_ns = due_ns - params_.imu_thread.spin_window_ns;
  const int64_t now_ns = wall_now_ns();
  if (now_ns < poll_from_ns) {
    // Early samples still wake us (the blocking path); otherwise we wake shortly before `due`.
    if (auto item = imu_queue_.pop_for(std::chrono::microseconds((poll_from_ns - now_ns) / 1000)))
      return item;
  }
  // About to poll for the next sample: apply an anchor that came during the sleep now, so its
  // re-integration (tens of µs) is not on the next sample's latency path.
  if (params_.mode == OutputMode::kImuRate && apply_new_anchor()) ++anchors_while_waiting_;
  // Late samples get a longer tail (the source's own wake-up is late too); it costs CPU only
  // while a sample is overdue, and after it the thread blocks again.
  const int64_t poll_until_ns = due_ns + kLatePollFactor * params_.imu_thread.spin_window_ns;
  while (wall_now_ns() < poll_until_ns) {
    if (imu_queue_.maybe_has_items()) {
      if (auto item = imu_queue_.try_pop()) {
        ++polled_;
        taken_by_polling_ = true;
        return item;
      }
    }
    cpu_relax();
  }
  return imu_queue_.pop_for(kIdleWait);  // late or missing sample: block again
}

bool FlightRuntime::apply_new_anchor() {
  const int64_t start_ns = wall_now_ns();
  std::optional<AnchorMessage> anchor = anchors_.take_if_newer(anchor_version_);
  if (!anchor) return false;
  propagator_.set_anchor(anchor->state, anchor->covariance, anchor->normaliser, anchor->degraded);
  const int64_t applied_ns = wall_now_ns();
  anchor_handover_.record_ns(applied_ns - anchor->ready_wall_ns);
  imu_anchor_.record_ns(applied_ns - start_ns);
  return true;
}

void FlightRuntime::imu_loop() {
  const ThreadUsage usage_at_start = ThreadUsage::now();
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
    // A polled sample waits only as long as the polling thread did not run (it does nothing but
    // poll): its tail is the thread being stalled, by the VM or interrupts, not a wake-up.
    (taken_by_polling_ ? imu_wait_polled_ : imu_wait_blocked_)
        .record_ns(taken_wall_ns - item->arrival_wall_ns);
    apply_new_anchor();  // the newest correction, if one came since the last check
    if (propagator_.has_anchor()) ++imu_after_anchor_;
    const int64_t propagate_start_ns = wall_now_ns();
    std::optional<flight::FlightOutput> out = propagator_.on_imu(item->sample);
    if (out) {
      const int64_t propagated_ns = wall_now_ns();
      sink_.on_odometry(*out, item->arrival_wall_ns);
      const int64_t now = wall_now_ns();
      imu_to_publish_.record_ns(now - item->arrival_wall_ns);
      imu_processing_.record_ns(now - taken_wall_ns);
      imu_propagate_.record_ns(propagated_ns - propagate_start_ns);
      imu_sink_.record_ns(now - propagated_ns);
      if (last_publish_wall_ns_ != 0) {
        const int64_t publish_interval_ns = now - last_publish_wall_ns_;
        const int64_t arrival_interval_ns = item->arrival_wall_ns - last_published_arrival_ns_;
        publish_interval_.record_ns(publish_interval_ns);
        arrival_interval_.record_ns(arrival_interval_ns);
        interval_added_us_.add(1e-3 *
                               static_cast<double>(publish_interval_ns - arrival_interval_ns));
      }
      last_publish_wall_ns_ = now;
      last_published_arrival_ns_ = item->arrival_wall_ns;
      ++outputs_;
      std::lock_guard<std::mutex> lock(latest_mutex_);
      latest_pose_ = PathPose{out->t_ns, out->p_w_i, out->q_w_i};
    }
    // After publishing: the hand-over to mapping may wake that thread (a futex call), which the
    // output need not wait for; the anchor it produces is µs-insensitive.
    mapping_queue_.push(MappingMessage{item->sample});
  }
  imu_thread_usage_ = ThreadUsage::now() - usage_at_start;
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
      // A prediction-only scan is not handed over: the IMU thread goes on dead-reckoning.
      if (scan_is_correction(scan)) {
        anchors_.publish(
            make_anchor(scan, pipeline_->estimator().accel_normaliser(), wall_now_ns()));
        // A polling IMU thread picks the anchor up before it polls; a blocked one is woken for it.
        if (params_.imu_thread.spin_window_ns <= 0) imu_queue_.wake();
      }
    } else {
      const flight::FlightOutput out = baseline_output(scan);
      sink_.on_odometry(out, 0);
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
  r.imu_anchor = imu_anchor_.summary();
  r.imu_wait_polled = imu_wait_polled_.summary();
  r.imu_wait_blocked = imu_wait_blocked_.summary();
  r.imu_propagate = imu_propagate_.summary();
  r.imu_sink = imu_sink_.summary();
  r.imu_thread_usage = imu_thread_usage_;
  r.anchors_while_waiting = anchors_while_waiting_;
  r.publish_interval = publish_interval_.summary();
  r.arrival_interval = arrival_interval_.summary();
  r.interval_added_mean_us = interval_added_us_.mean();
  r.interval_added_stddev_us = interval_added_us_.stddev();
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
  r.cpu_kept_awake = kept_awake_;
  r.notes = notes_;
  return r;
}

}  // namespace frlio::runtime
