// Output-layer parameters (YAML `publish` and `flight`): read here so one file configures a run;
// the flight layer consumes them. Plain data, no behaviour.
#pragma once

#include <string>

namespace frlio::io {

/// publish.mode: odometry at IMU rate (flight-ready) or once per scan (FAST-LIO baseline).
enum class PublishMode { kImuRate, kScanRate };

/// Section `publish` (FAST-LIO keys plus the output rate choice).
struct PublishParams {
  PublishMode mode = PublishMode::kImuRate;
  double path_rate_hz = 10.0;           ///< path poses appended at this rate
  double vel_filter_alpha = 1.0;        ///< EMA factor on the published twist (1 = no filtering)
  bool path_en = true;                  ///< FAST-LIO publish.path_en
  bool scan_publish_en = true;          ///< FAST-LIO publish.scan_publish_en
  bool dense_publish_en = true;         ///< FAST-LIO publish.dense_publish_en
  bool scan_bodyframe_pub_en = false;   ///< FAST-LIO publish.scan_bodyframe_pub_en
  std::string odom_frame = "odom";      ///< header.frame_id of odometry
  std::string body_frame = "imu_link";  ///< child_frame_id (the IMU origin)
};

/// flight.propagation: fr-lio's one-sample zero-order hold, or integrating every buffered sample.
enum class PropagationMode { kSingleStep, kIntegrated };

/// Section `flight` (ours): the IMU-rate forward propagator.
struct FlightParams {
  PropagationMode propagation = PropagationMode::kIntegrated;
  double chain_after_s = 0.5;       ///< kSingleStep: re-anchor after this long without a correction
  double alpha = 0.05;              ///< smoothing factor of the correction blend / EMA
  double imu_only_horizon_s = 1.0;  ///< IMU-only output beyond this age is flagged invalid
};

/// Section `pcd_save` (FAST-LIO keys; the replay command writes the map when enabled).
struct PcdSaveParams {
  bool pcd_save_en = true;
  int interval = -1;  ///< FAST-LIO: scans per PCD file, -1 = one file
};

}  // namespace frlio::io
