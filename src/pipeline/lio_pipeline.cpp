// LioPipeline: sync rules (scan waits until IMU covers its end), bounded queues, event reporting.
#include "pipeline/lio_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <utility>

#include <time.h>

namespace frlio::pipeline {
namespace {

constexpr size_t kMaxQueuedEvents = 8192;
constexpr int64_t kTimeSyncThresholdNs = 1'000'000'000;  // FAST-LIO: clocks differing by > 1 s

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

bool finite(const core::ImuSample& s) {
  return s.gyro_rad_s.allFinite() && s.acc_raw.allFinite();
}

}  // namespace

LioPipeline::LioPipeline(const PipelineParams& params)
    : params_(params),
      accumulator_(params.accumulator),
      preprocessor_(params.preprocess),
      estimator_(params.estimator),
      offset_ns_(std::llround(params.estimator.time_offset_lidar_to_imu_s * 1e9)) {}

LioPipeline::~LioPipeline() = default;

void LioPipeline::event(PipelineEvent::Kind kind, int64_t t_ns, int64_t value) {
  if (events_.size() < kMaxQueuedEvents) events_.push_back({kind, t_ns, value, {}});
}

std::vector<PipelineEvent> LioPipeline::take_events() {
  forward_accumulator_events();
  std::vector<PipelineEvent> out;
  out.swap(events_);
  return out;
}

void LioPipeline::forward_accumulator_events() {
  for (const core::AccumulatorEvent& e : accumulator_.take_events()) {
    if (events_.size() >= kMaxQueuedEvents) break;
    events_.push_back({PipelineEvent::Kind::kAccumulator, e.t_ns, e.value_ns, e.kind});
  }
}

int64_t LioPipeline::imu_in_lidar_clock(int64_t t_ns) const {
  return t_ns - offset_ns_;
}

void LioPipeline::add_imu(const core::ImuSample& sample_in) {
  ++stats_.imu_in;
  core::ImuSample sample = sample_in;
  sample.t_ns += time_sync_offset_ns_;
  if (!finite(sample)) {
    ++stats_.imu_invalid;
    event(PipelineEvent::Kind::kImuInvalid, sample.t_ns, 0);
    return;
  }
  if (have_imu_) {
    const int64_t dt = sample.t_ns - newest_imu_ns_;
    if (dt == 0) {
      ++stats_.imu_duplicates;
      event(PipelineEvent::Kind::kImuDuplicate, sample.t_ns, 0);
      return;
    }
    if (dt < 0 && -dt <= params_.imu_clock_jump_ns) {
      ++stats_.imu_out_of_order;
      event(PipelineEvent::Kind::kImuOutOfOrder, sample.t_ns, -dt);
      return;
    }
    if (dt < 0) {
      // The IMU clock restarted: nothing buffered is comparable with the new stamps any more.
      ++stats_.imu_clock_jumps;
      event(PipelineEvent::Kind::kImuClockJump, sample.t_ns, -dt);
      estimator_.reset();
      imu_queue_.clear();
      stats_.scans_dropped_stale += static_cast<int64_t>(pending_.size());
      pending_.clear();
      have_processed_ = false;
      have_imu_ = false;
    } else if (dt > params_.sync.imu_gap_ns) {
      ++stats_.imu_gaps;
      stats_.imu_gap_max_ns = std::max(stats_.imu_gap_max_ns, dt);
      event(PipelineEvent::Kind::kImuGap, newest_imu_ns_, dt);
    }
  }
  if (!have_imu_) first_imu_ns_ = sample.t_ns;
  have_imu_ = true;
  newest_imu_ns_ = sample.t_ns;
  ++stats_.imu_used;
  if (imu_observer_) imu_observer_(sample);
  imu_queue_.push_back(sample);
  // Bounded buffer (max_imu_buffer, 20 s at 200 Hz by default): beyond it the oldest samples go
  // to the estimator early, which keeps what it needs (e.g. the init window) under its own bound.
  while (static_cast<int>(imu_queue_.size()) > params_.sync.max_imu_buffer) {
    estimator_.add_imu(imu_queue_.front());
    imu_queue_.pop_front();
  }
  try_process(false);
}

void LioPipeline::add_lidar(const core::LidarPacket& packet) {
  ++stats_.lidar_packets_in;
  assembled_.clear();
  accumulator_.add(packet, assembled_);
  on_assembled(assembled_);
  try_process(false);
}

void LioPipeline::finish() {
  assembled_.clear();
  accumulator_.flush(assembled_);
  on_assembled(assembled_);
  try_process(false);
  try_process(true);
  forward_accumulator_events();
}

void LioPipeline::on_assembled(std::vector<core::AssembledScan>& scans) {
  for (core::AssembledScan& a : scans) {
    ++stats_.scans_assembled;
    if (params_.sync.drop_short_scans && (a.flags & core::kScanShort)) {
      ++stats_.scans_dropped_short;
      event(PipelineEvent::Kind::kScanDroppedShort, a.scan.end_ns, a.scan.end_ns - a.scan.start_ns);
      continue;
    }
    if (params_.time_sync_en && !time_sync_done_ && have_imu_) {
      // FAST-LIO's coarse fix for unsynchronised clocks: one offset, decided once.
      const int64_t diff = a.scan.start_ns - imu_in_lidar_clock(newest_imu_ns_);
      time_sync_done_ = true;
      if (std::llabs(diff) > kTimeSyncThresholdNs) {
        time_sync_offset_ns_ = diff;
        stats_.time_sync_offset_ns = diff;
        for (core::ImuSample& s : imu_queue_) s.t_ns += diff;
        newest_imu_ns_ += diff;
        first_imu_ns_ += diff;
        event(PipelineEvent::Kind::kTimeSyncOffset, a.scan.start_ns, diff);
      }
    }
    // LiDAR time went back (accumulator reset): waiting scans of the old timebase can never be
    // processed in order any more.
    while (!pending_.empty() && pending_.back().info.end_ns >= a.scan.end_ns) {
      ++stats_.scans_dropped_stale;
      event(PipelineEvent::Kind::kScanDroppedStale, pending_.back().info.end_ns,
            pending_.back().info.end_ns - a.scan.end_ns);
      pending_.pop_back();
    }
    PendingScan p;
    p.info.start_ns = a.scan.start_ns;
    p.info.end_ns = a.scan.end_ns;
    p.info.window_start_ns = a.window_start_ns;
    p.info.window_end_ns = a.window_end_ns;
    p.info.flags = a.flags;
    p.info.packets = a.packets;
    p.info.missing_ns = a.missing_ns;
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0_ms = thread_cpu_ms();
    p.info.preprocess = preprocessor_.process(a.scan, p.scan);
    p.info.preprocess_cpu_ms = thread_cpu_ms() - cpu0_ms;
    p.info.preprocess_ms = ms_since(t0);
    pending_.push_back(std::move(p));
    if (static_cast<int>(pending_.size()) > params_.sync.max_pending_scans) {
      ++stats_.scans_dropped_no_imu;
      event(PipelineEvent::Kind::kScanDroppedNoImu, pending_.front().info.end_ns, 0);
      pending_.pop_front();
    }
  }
}

void LioPipeline::try_process(bool at_finish) {
  while (!pending_.empty()) {
    const PendingScan& p = pending_.front();
    if (have_processed_ && p.info.end_ns <= last_processed_end_ns_) {
      ++stats_.scans_dropped_stale;
      event(PipelineEvent::Kind::kScanDroppedStale, p.info.end_ns,
            last_processed_end_ns_ - p.info.end_ns);
      pending_.pop_front();
      continue;
    }
    if (have_imu_ && p.info.end_ns < imu_in_lidar_clock(first_imu_ns_)) {
      ++stats_.scans_before_imu;
      event(PipelineEvent::Kind::kScanBeforeImu, p.info.end_ns,
            imu_in_lidar_clock(first_imu_ns_) - p.info.end_ns);
      pending_.pop_front();
      continue;
    }
    const bool covered =
        have_imu_ && imu_in_lidar_clock(newest_imu_ns_) >= p.info.end_ns + params_.sync.imu_lead_ns;
    if (!covered && !at_finish) return;  // LiDAR ahead of IMU: wait
    if (!covered) ++stats_.scans_at_finish;
    process_front();
  }
}

void LioPipeline::process_front() {
  PendingScan p = std::move(pending_.front());
  pending_.pop_front();
  // Estimator contract: every sample up to scan end, plus the first one after it.
  int fed = 0;
  while (!imu_queue_.empty() && imu_in_lidar_clock(imu_queue_.front().t_ns) <= p.info.end_ns) {
    estimator_.add_imu(imu_queue_.front());
    imu_queue_.pop_front();
    ++fed;
  }
  if (!imu_queue_.empty()) {
    estimator_.add_imu(imu_queue_.front());
    imu_queue_.pop_front();
    ++fed;
  }
  core::ScanResult result = std::move(out_.result);  // keep its buffers warm
  out_ = std::move(p.info);
  out_.result = std::move(result);
  out_.index = stats_.scans_processed;
  out_.imu_samples_fed = fed;
  estimator_.process_scan(p.scan, out_.result);
  ++stats_.scans_processed;
  const auto status = static_cast<size_t>(out_.result.status);
  if (status < std::size(stats_.status_counts)) ++stats_.status_counts[status];
  have_processed_ = true;
  last_processed_end_ns_ = out_.end_ns;
  if (scan_observer_) scan_observer_(out_);
}

}  // namespace frlio::pipeline
