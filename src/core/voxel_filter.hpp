// Centroid voxel filter for the deskewed scan (mapping.filter_size_surf), deterministic and
// allocation-free once warm. Hand-written: PCL's VoxelGrid is not a dependency of core.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/estimator_params.hpp"

namespace frlio::core {

class VoxelFilter {
 public:
  /// One point per occupied voxel of side leaf_m (origin-anchored grid), in voxel-key order.
  /// Non-finite input points are dropped.
  void apply(std::span<const Eigen::Vector3f> in, double leaf_m, std::vector<Eigen::Vector3f>& out,
             VoxelRepresentative mode = VoxelRepresentative::kNearestToCentre);

 private:
  struct CellIndex {
    std::array<int32_t, 3> cell;
    uint32_t index;
  };
  std::vector<CellIndex> cells_;
  std::vector<std::pair<uint64_t, uint32_t>> keys_;
  std::vector<std::pair<uint64_t, uint32_t>> keys_scratch_;
};

}  // namespace frlio::core
