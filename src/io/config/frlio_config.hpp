// FrlioConfig: every parameter of a run as plain structs with defaults, and its validation.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/estimator_params.hpp"
#include "core/input/preprocessor.hpp"
#include "core/input/scan_accumulator.hpp"
#include "core/input/sync_params.hpp"
#include "io/config/output_params.hpp"

namespace frlio::io {

/// Section `common` (FAST-LIO; time_offset_lidar_to_imu lives in EstimatorParams).
struct CommonParams {
  std::string lid_topic = "/livox/lidar";
  std::string imu_topic = "/livox/imu";
  bool time_sync_en = false;  ///< FAST-LIO's coarse one-time offset when clocks differ by > 1 s
};

/// Mapping.fov_degree is stored for FAST-LIO compatibility (the map uses det_range).
struct FovParams {
  double fov_degree = 360.0;
};

/// One run's configuration. Defaults are FAST-LIO's Mid-360 values unless noted.
struct FrlioConfig {
  CommonParams common;
  core::PreprocessParams preprocess;
  core::EstimatorParams estimator;  ///< sections mapping, init, initial_cov
  FovParams fov;
  core::AccumulatorParams accumulator;
  core::SyncParams sync;
  PublishParams publish;
  FlightParams flight;
  PcdSaveParams pcd_save;
  /// Unknown scalar keys of `publish` and `flight`, verbatim ("publish.foo" → "1.5"), for layers
  /// that read options this struct does not know yet. They also produce a warning.
  std::map<std::string, std::string> extra;

  /// Every problem found, each "section.key: reason" (empty = valid).
  [[nodiscard]] std::vector<std::string> validate() const;
};

}  // namespace frlio::io
