// LiDAR/IMU synchronisation parameters shared by the offline pipeline and the realtime runtime.
#pragma once

#include <cstdint>

namespace frlio::core {

/// How scans wait for IMU data (YAML: `common.time_offset_lidar_to_imu` lives in EstimatorParams;
/// these are section `sync`, ours).
struct SyncParams {
  /// A scan is processed once the newest IMU stamp is >= scan end + this margin.
  int64_t imu_lead_ns = 0;
  /// Two consecutive IMU samples further apart than this are an IMU gap (reported).
  int64_t imu_gap_ns = 50'000'000;
  /// Scans waiting for IMU beyond this count: the oldest is dropped (IMU stalled), counted.
  int max_pending_scans = 20;
  /// IMU samples kept while no scan needs them (bounded buffer).
  int max_imu_buffer = 4000;
  /// Skip scans the accumulator flagged kScanShort (they are still counted).
  bool drop_short_scans = false;
};

}  // namespace frlio::core
