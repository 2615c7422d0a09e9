// Deterministic hash-grid voxel downsampling of LiDAR points (keeps per-point times usable).
#pragma once

#include <vector>

#include "core/sensor_types.hpp"

namespace frlio::core {

/// What represents a voxel.
enum class VoxelMode {
  kNearestToCentre,  ///< the input point closest to the voxel centre (a real point, real time)
  kCentroid,         ///< mean position, intensity and time; line/tag of the voxel's first point
};

/// Downsamples `in` on a grid of cubes with side `leaf_m` (> 0) anchored at the origin. The result
/// is sorted by time; equal inputs give equal outputs (no dependence on hash iteration order).
/// Points must be finite (cells beyond ±2e9 leaves are clamped together).
/// Throws std::invalid_argument if leaf_m <= 0.
std::vector<LidarPoint> voxel_downsample(const std::vector<LidarPoint>& in, double leaf_m,
                                         VoxelMode mode = VoxelMode::kNearestToCentre);

}  // namespace frlio::core
