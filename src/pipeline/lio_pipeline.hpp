// LioPipeline: decoded messages in arrival order → scan accumulator → preprocessor → Estimator,
// with IMU/LiDAR synchronisation. The offline replay and the realtime runtime share this class.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "core/estimator.hpp"
#include "core/estimator_params.hpp"
#include "core/input/preprocessor.hpp"
#include "core/input/scan_accumulator.hpp"
#include "core/input/sync_params.hpp"
#include "core/sensor_types.hpp"

namespace frlio::pipeline {

/// Everything the pipeline needs (io::FrlioConfig maps onto it: see config_bridge.hpp).
struct PipelineParams {
  core::AccumulatorParams accumulator;
  core::PreprocessParams preprocess;
  core::EstimatorParams estimator;
  core::SyncParams sync;
  bool time_sync_en = false;  ///< common.time_sync_en: one-time coarse LiDAR/IMU clock offset
  /// An IMU stamp this far behind the newest is a clock reset (estimator reset), not a reorder.
  int64_t imu_clock_jump_ns = 1'000'000'000;
};

/// Something the pipeline noticed (returned through take_events(), never printed).
struct PipelineEvent {
  enum class Kind {
    kAccumulator,       ///< see `accumulator`
    kImuGap,            ///< value_ns = gap between consecutive IMU samples
    kImuOutOfOrder,     ///< IMU sample older than the newest: dropped; value_ns = how much older
    kImuDuplicate,      ///< same stamp as the newest: dropped
    kImuInvalid,        ///< non-finite values: dropped
    kImuClockJump,      ///< IMU stamps jumped back by value_ns: estimator reset
    kScanDroppedNoImu,  ///< too many scans waiting for IMU: oldest dropped
    kScanDroppedStale,  ///< scan ends before the previous processed scan: dropped
    kScanDroppedShort,  ///< sync.drop_short_scans
    kScanBeforeImu,     ///< scan ended before the first IMU sample: dropped
    kTimeSyncOffset,    ///< time_sync_en: IMU stamps shifted by value_ns from now on
  };
  Kind kind = Kind::kImuGap;
  int64_t t_ns = 0;
  int64_t value_ns = 0;
  core::AccumulatorEvent::Kind accumulator = core::AccumulatorEvent::Kind::kGap;
};

/// One processed scan, handed to the observer.
struct ScanOutput {
  int64_t index = 0;     ///< 0-based count of processed scans
  int64_t start_ns = 0;  ///< scan time extent (all raw points)
  int64_t end_ns = 0;
  int64_t window_start_ns = 0;  ///< accumulator window
  int64_t window_end_ns = 0;
  uint32_t flags = 0;  ///< core::ScanFlags
  int packets = 0;
  int64_t missing_ns = 0;
  core::PreprocessStats preprocess;
  double preprocess_ms = 0;      ///< wall time of the preprocessor
  double preprocess_cpu_ms = 0;  ///< thread CPU time of the preprocessor
  int imu_samples_fed = 0;       ///< IMU samples handed to the estimator for this scan
  core::ScanResult result;       ///< estimator output (state at end_ns when has_state(status))
};

/// Counters over the pipeline's life.
struct PipelineStats {
  int64_t imu_in = 0;
  int64_t imu_used = 0;
  int64_t imu_out_of_order = 0;
  int64_t imu_duplicates = 0;
  int64_t imu_invalid = 0;
  int64_t imu_gaps = 0;
  int64_t imu_gap_max_ns = 0;
  int64_t imu_clock_jumps = 0;
  int64_t lidar_packets_in = 0;
  int64_t scans_assembled = 0;
  int64_t scans_processed = 0;
  int64_t scans_dropped_no_imu = 0;
  int64_t scans_dropped_stale = 0;
  int64_t scans_dropped_short = 0;
  int64_t scans_before_imu = 0;
  int64_t scans_at_finish = 0;  ///< processed by finish() without full IMU coverage
  int64_t time_sync_offset_ns = 0;
  int64_t status_counts[16] = {};  ///< by core::ScanStatus value
};

/// Not thread-safe: one thread calls add_imu/add_lidar in arrival order (the realtime runtime
/// wraps it with its own queues). Observers run inside those calls.
class LioPipeline {
 public:
  using ScanObserver = std::function<void(const ScanOutput&)>;
  using ImuObserver = std::function<void(const core::ImuSample&)>;

  /// Throws std::invalid_argument (from the components) on invalid params: validate first.
  explicit LioPipeline(const PipelineParams& params);
  ~LioPipeline();
  LioPipeline(const LioPipeline&) = delete;
  LioPipeline& operator=(const LioPipeline&) = delete;

  /// Called for every processed scan (corrected state, covariance, timings, registered points).
  void set_scan_observer(ScanObserver observer) { scan_observer_ = std::move(observer); }
  /// Called for every accepted IMU sample (after dedupe / ordering / time-sync shift), before
  /// any scan it completes is processed: the hook for an IMU-rate output layer.
  void set_imu_observer(ImuObserver observer) { imu_observer_ = std::move(observer); }

  void add_imu(const core::ImuSample& sample);
  void add_lidar(const core::LidarPacket& packet);
  /// End of stream: flushes the accumulator and processes every waiting scan with the IMU there is.
  void finish();

  [[nodiscard]] std::vector<PipelineEvent> take_events();
  [[nodiscard]] const PipelineStats& stats() const { return stats_; }
  [[nodiscard]] const core::AccumulatorStats& accumulator_stats() const {
    return accumulator_.stats();
  }
  [[nodiscard]] const core::Estimator& estimator() const { return estimator_; }
  [[nodiscard]] const PipelineParams& params() const { return params_; }
  /// Scans preprocessed and waiting for IMU coverage.
  [[nodiscard]] size_t pending_scans() const { return pending_.size(); }

 private:
  struct PendingScan {
    core::LidarScan scan;  // preprocessed
    ScanOutput info;       // everything but the result
  };

  void on_assembled(std::vector<core::AssembledScan>& scans);
  void try_process(bool at_finish);
  void process_front();
  void forward_accumulator_events();
  void event(PipelineEvent::Kind kind, int64_t t_ns, int64_t value);
  [[nodiscard]] int64_t imu_in_lidar_clock(int64_t t_ns) const;

  PipelineParams params_;
  core::ScanAccumulator accumulator_;
  core::Preprocessor preprocessor_;
  core::Estimator estimator_;
  ScanObserver scan_observer_;
  ImuObserver imu_observer_;
  PipelineStats stats_;
  std::vector<PipelineEvent> events_;

  std::deque<core::ImuSample> imu_queue_;  // accepted, not yet handed to the estimator
  bool have_imu_ = false;
  int64_t newest_imu_ns_ = 0;  // IMU clock (after time-sync shift)
  int64_t first_imu_ns_ = 0;   // since the last reset
  bool time_sync_done_ = false;
  int64_t time_sync_offset_ns_ = 0;
  int64_t offset_ns_ = 0;  // common.time_offset_lidar_to_imu in ns

  std::deque<PendingScan> pending_;
  bool have_processed_ = false;
  int64_t last_processed_end_ns_ = 0;
  ScanOutput out_;  // reused between scans (allocation-free once warm)
  std::vector<core::AssembledScan> assembled_;
};

}  // namespace frlio::pipeline
