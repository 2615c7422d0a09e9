// Output-layer parameters (YAML `publish` and `flight`): read here so one file configures a run;
// the flight layer consumes them. Plain data, no behaviour.
#pragma once

#include <string>

#include "flight/flight_params.hpp"

namespace frlio::io {

/// publish.mode: odometry at IMU rate (flight-ready) or once per scan (FAST-LIO baseline).
enum class PublishMode { kImuRate, kScanRate };

/// Section `publish` (FAST-LIO keys plus the output rate choice).
struct PublishParams {
  PublishMode mode = PublishMode::kImuRate;
  double path_rate_hz = 10.0;  ///< path poses appended at this rate
  /// fr-lio's name for the twist EMA factor: read for config compatibility and used as flight.alpha
  /// only when the file's `flight` section does not set `alpha` (flight.alpha wins otherwise).
  double vel_filter_alpha = 1.0;
  bool path_en = true;                  ///< FAST-LIO publish.path_en
  bool scan_publish_en = true;          ///< FAST-LIO publish.scan_publish_en
  bool dense_publish_en = true;         ///< FAST-LIO publish.dense_publish_en
  bool scan_bodyframe_pub_en = false;   ///< FAST-LIO publish.scan_bodyframe_pub_en
  std::string odom_frame = "odom";      ///< header.frame_id of odometry
  std::string body_frame = "imu_link";  ///< child_frame_id (the IMU origin)
};

/// Section `flight` (ours): the flight layer's own parameter struct, parsed here and consumed as is
/// (one struct, one parse). Its validate() names each key.
using PropagationMode = flight::PropagationMode;
using FlightParams = flight::FlightParams;

/// Section `pcd_save` (FAST-LIO keys; the replay command writes the map when enabled).
struct PcdSaveParams {
  bool pcd_save_en = true;
  int interval = -1;  ///< FAST-LIO: scans per PCD file, -1 = one file
};

}  // namespace frlio::io
