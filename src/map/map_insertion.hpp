// FAST-LIO's map insertion policy: which scan points (world frame, after the update) go into
// the map with on-tree downsampling, which go in as they are, and which are skipped, decided
// from each point's nearest map neighbours found by the last search.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "map/ikd_tree.hpp"

namespace frlio::map {

struct MapInsertionParams {
  float voxel_m = 0.5f;      ///< mapping.filter_size_map (must equal the tree's voxel)
  int num_match_points = 5;  ///< neighbours the skip test needs (FAST-LIO NUM_MATCH_POINTS)
};

enum class InsertionCase {
  kDownsampled,  ///< case 3 (and: no neighbours, initial phase): insert with downsampling
  kPlain,        ///< case 1: nearest neighbour outside the voxel on every axis: insert as is
  kSkip,         ///< case 2: a neighbour is already closer to the voxel centre
  kInvalid       ///< non-finite point: dropped
};

/// Decides one point. `nearest` is nearest first (as IkdTree::knn returns it).
[[nodiscard]] InsertionCase classify_insertion(const Eigen::Vector3f& p_w,
                                               std::span<const Eigen::Vector3f> nearest,
                                               const MapInsertionParams& params);

struct MapInsertionPlan {
  std::vector<Eigen::Vector3f> with_downsample;
  std::vector<Eigen::Vector3f> without_downsample;
  std::size_t skipped = 0;
  std::size_t invalid = 0;
  void clear() {
    with_downsample.clear();
    without_downsample.clear();
    skipped = 0;
    invalid = 0;
  }
};

/// Classifies a batch. neighbours[i] belongs to points_w[i] (sizes must match: throws
/// std::invalid_argument otherwise). With `initial_phase` (FAST-LIO: the first 0.1 s after
/// init) every finite point is inserted with downsampling. `out` is cleared first.
void plan_map_insertion(std::span<const Eigen::Vector3f> points_w,
                        std::span<const KnnResult> neighbours, const MapInsertionParams& params,
                        bool initial_phase, MapInsertionPlan& out);

struct MapInsertionCounts {
  std::size_t inserted_downsampled = 0;  ///< points the tree kept from with_downsample
  std::size_t inserted_plain = 0;        ///< without_downsample points inserted
};

/// Inserts a plan (plain points first, then the downsampled ones, as FAST-LIO does).
MapInsertionCounts apply_map_insertion(IkdTree& tree, const MapInsertionPlan& plan);

}  // namespace frlio::map
