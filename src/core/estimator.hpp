// The LiDAR-inertial estimator: static IMU init, IMU propagation, deskew, iterated ESKF update
// against an incremental k-d tree map (FAST-LIO2's algorithm, without its globals).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/estimator_params.hpp"
#include "core/imu_model.hpp"
#include "core/nav_state.hpp"
#include "core/sensor_types.hpp"

namespace frlio::core {

/// What happened to one scan. Data conditions only: the estimator stays usable after each.
enum class ScanStatus {
  kInitialising,        ///< collecting the static IMU window; scan consumed, no state yet
  kInitialised,         ///< IMU init completed on this scan (state valid, map not yet built)
  kRejectedInitMotion,  ///< the init window moved (gyro/acc spread): window restarted
  kRejectedInitAccel,   ///< implausible static accelerometer norm: window restarted
  kMapInitialised,      ///< first scan after init: map built, no update (state = prediction)
  kOk,                  ///< updated
  kDegraded,            ///< updated, but the registration information is degenerate
  kNoEffectivePoints,   ///< no point found a plane: state = IMU prediction, map not updated
  kTooFewPoints,        ///< empty (or all-invalid) scan: state = IMU prediction
  kImuGap,              ///< IMU does not cover the scan (gap > max_imu_gap_s): scan skipped
  kStaleScan,           ///< scan ends before the current state time: scan skipped
};
[[nodiscard]] std::string_view to_string(ScanStatus status);
/// True when the result carries a valid state (everything but the init and skipped statuses).
[[nodiscard]] bool has_state(ScanStatus status);

/// Time spent per stage of process_scan, µs: wall time in ScanResult::timings, this thread's CPU
/// time in ScanResult::cpu_timings (the useful figure on a loaded machine).
struct ScanTimings {
  double propagate_us = 0;   ///< IMU forward propagation (state + covariance)
  double deskew_us = 0;      ///< backward deskew of every point to scan end
  double downsample_us = 0;  ///< filter_size_surf voxel filter
  double update_us = 0;      ///< k-NN search, plane fits and IESKF iterations
  double map_us = 0;         ///< local-cube move, box delete, insertion
  double total_us = 0;
};

/// Outcome of one scan.
struct ScanResult {
  ScanStatus status = ScanStatus::kInitialising;
  NavState state;                                ///< corrected state at scan end (t_ns = scan end)
  StateMatrix covariance = StateMatrix::Zero();  ///< posterior of THIS scan (error-state order)
  ScanTimings timings;                           ///< wall
  ScanTimings cpu_timings;                       ///< thread CPU time (CLOCK_THREAD_CPUTIME_ID)
  int input_points = 0;                          ///< valid points received
  int downsampled_points = 0;                    ///< after the filter_size_surf voxel filter
  int registration_points = 0;  ///< of those, within mapping.max_registration_points
  int effective_points = 0;     ///< points with an accepted plane in the last pass
  int iterations = 0;           ///< IESKF passes run
  bool converged = false;       ///< stopped on the convergence test (not on the pass limit)
  bool standstill = false;      ///< the standstill hold's zero velocity was fused (standstill.hpp)
  /// Smallest eigenvalue of the position / rotation 3×3 blocks of HᵀH (unweighted; m⁰ and m²),
  /// HᵀH accumulated over the effective points of the last pass. Small = degenerate direction.
  double min_eig_position = 0;
  double min_eig_rotation = 0;
  /// The least constrained position direction (world) and what the surfaces facing it give
  /// (RegistrationOutcome::weak_axis_information); the degeneracy test uses both.
  Eigen::Vector3d weak_axis_position = Eigen::Vector3d::Zero();
  double weak_axis_information = 0;
  int weak_axis_facing_points = 0;
  std::size_t map_points = 0;  ///< valid points in the map after this scan
  /// Every valid input point, deskewed to scan end and registered with the corrected state (w).
  std::vector<Eigen::Vector3f> registered_points_w;
};

/// Counters over the estimator's life (diagnostics).
struct EstimatorCounters {
  std::size_t imu_received = 0;
  std::size_t imu_dropped_out_of_order = 0;  ///< stamp ≤ previous sample's: dropped
  std::size_t imu_dropped_invalid = 0;       ///< non-finite values: dropped
  std::size_t imu_dropped_overflow = 0;      ///< buffer bound reached (no scans): oldest dropped
  std::size_t points_dropped_invalid = 0;    ///< non-finite coordinates
  std::size_t scans_processed = 0;
};

class Estimator {
 public:
  /// Throws std::invalid_argument naming the key if params.validate() fails (caller bug).
  explicit Estimator(const EstimatorParams& params);
  ~Estimator();
  Estimator(Estimator&&) noexcept;
  Estimator& operator=(Estimator&&) noexcept;
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Buffers one IMU sample (raw units; stamps shifted by time_offset_lidar_to_imu_s).
  /// Samples must arrive in time order; older or duplicate stamps are dropped and counted.
  void add_imu(const ImuSample& sample);

  /// Processes one preprocessed scan (LiDAR frame, sorted by time, points in [start, end]).
  /// Feed every IMU sample up to scan.end_ns (and one after, if available) first.
  [[nodiscard]] ScanResult process_scan(const LidarScan& scan);
  /// Same, reusing `out`'s buffers (allocation-free once warm).
  void process_scan(const LidarScan& scan, ScanResult& out);

  [[nodiscard]] bool initialised() const;
  /// Latest corrected (or predicted) state and its covariance; meaningful once initialised().
  [[nodiscard]] const NavState& state() const;
  [[nodiscard]] const StateMatrix& covariance() const;
  /// The accelerometer normalisation decided at init (identity before).
  [[nodiscard]] const AccelNormaliser& accel_normaliser() const;
  [[nodiscard]] const EstimatorParams& params() const;
  [[nodiscard]] EstimatorCounters counters() const;
  /// Points currently in the local map (world frame).
  [[nodiscard]] std::vector<Eigen::Vector3f> map_points() const;
  [[nodiscard]] std::size_t map_size() const;
  /// Back to the freshly constructed state (map, IMU buffer and init cleared), except that once
  /// the vehicle has moved the standstill hold is not armed again (it may be in the air).
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace frlio::core
