// Scan preprocessing: Livox line/tag filter, decimation, blind zone, duplicates, invalid points and
// an optional voxel downsample, with a count of what each stage dropped.
#pragma once

#include <cstdint>

#include "core/input/voxel_downsample.hpp"
#include "core/sensor_types.hpp"

namespace frlio::core {

/// preprocess.lidar_type, FAST-LIO numbering (1 Livox, 2 Velodyne, 3 Ouster) plus a generic cloud.
enum class LidarType { kLivox = 1, kVelodyne = 2, kOuster = 3, kGeneric = 4 };

/// Unit of a PointCloud2 per-point time field (preprocess.timestamp_unit: 0 s, 1 ms, 2 µs, 3 ns).
enum class TimestampUnit { kSecond = 0, kMillisecond = 1, kMicrosecond = 2, kNanosecond = 3 };

/// Parameters of Preprocessor (YAML section `preprocess`).
struct PreprocessParams {
  LidarType lidar_type = LidarType::kLivox;
  int scan_line = 4;     ///< Livox: keep line < scan_line (Mid-360 4, Avia 6)
  double blind_m = 0.5;  ///< drop range <= blind
  TimestampUnit timestamp_unit = TimestampUnit::kNanosecond;  ///< used when decoding PointCloud2
  double scan_rate_hz = 10.0;  ///< nominal scan rate (Velodyne time synthesis, sanity checks)
  int point_filter_num = 2;    ///< keep every n-th point that passed the line/tag filter
  double voxel_size_m = 0.0;   ///< > 0: voxel downsample here (0: leave it to the estimator)
  VoxelMode voxel_mode = VoxelMode::kNearestToCentre;
  double max_abs_coord_m = 1.0e4;  ///< |x|, |y| or |z| beyond this: corrupt point
};

/// Points removed by each stage, in stage order, and what is left.
struct PreprocessStats {
  int64_t input = 0;
  int64_t invalid = 0;    ///< NaN/Inf or absurd coordinates
  int64_t line_tag = 0;   ///< Livox line >= scan_line or tag return bits not 00/01
  int64_t duplicate = 0;  ///< same x, y, z as the previous input point
  int64_t decimated = 0;  ///< removed by point_filter_num
  int64_t blind = 0;      ///< range <= blind
  int64_t voxel = 0;      ///< merged by the voxel grid
  int64_t output = 0;
};

/// Stateless apart from its parameters; one instance may serve many scans.
class Preprocessor {
 public:
  /// Throws std::invalid_argument on inconsistent params (caller bug; validate config first).
  explicit Preprocessor(const PreprocessParams& params = {});

  /// Filters `in` into `out` (cleared first; must not alias `in`). out.start_ns/end_ns are the
  /// min/max times of ALL input points, so decimation never shortens the scan; with no input
  /// points they are copied from `in`. Output points keep time order.
  PreprocessStats process(const LidarScan& in, LidarScan& out) const;

  [[nodiscard]] const PreprocessParams& params() const { return params_; }

 private:
  PreprocessParams params_;
};

/// Livox tag test: bits 5-4 (return index) must be 00 or 01.
constexpr bool livox_tag_ok(uint8_t tag) {
  return (tag & 0x30) == 0x00 || (tag & 0x30) == 0x10;
}

}  // namespace frlio::core
