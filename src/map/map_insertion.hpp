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
  /// Skip a point that only repeats a mapped surface (kSkipSurface). Off: FAST-LIO, whose map
  /// keeps filling the voxels beside each surface with range noise.
  bool skip_represented_surface = false;
};

enum class InsertionCase {
  kDownsampled,  ///< case 3 (and: no neighbours, initial phase): insert with downsampling
  kPlain,        ///< case 1: nearest neighbour outside the voxel on every axis: insert as is
  kSkip,         ///< case 2: a neighbour is already closer to the voxel centre
  /// Within voxel/4 of its fitted plane, and its projection onto the plane falls in a voxel
  /// (its own or another) that already holds one of its neighbours: the surface is mapped there,
  /// and the point only adds range noise to it.
  kSkipSurface,
  kInvalid  ///< non-finite point: dropped
};

/// A point's fitted plane in the world, n·p + d = 0 (n unit); n = 0: no plane.
struct InsertionPlane {
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  float d = 0.0f;
};

/// Decides one point. `nearest` is nearest first (as IkdTree::knn returns it); `plane` is only
/// read with params.skip_represented_surface.
[[nodiscard]] InsertionCase classify_insertion(const Eigen::Vector3f& p_w,
                                               std::span<const Eigen::Vector3f> nearest,
                                               const MapInsertionParams& params,
                                               const InsertionPlane& plane = {});

struct MapInsertionPlan {
  std::vector<Eigen::Vector3f> with_downsample;
  std::vector<Eigen::Vector3f> without_downsample;
  std::size_t skipped = 0;
  std::size_t skipped_surface = 0;  ///< kSkipSurface (also counted in skipped)
  std::size_t invalid = 0;
  void clear() {
    with_downsample.clear();
    without_downsample.clear();
    skipped = 0;
    skipped_surface = 0;
    invalid = 0;
  }
};

/// Classifies a batch. neighbours[i] belongs to points_w[i] (sizes must match: throws
/// std::invalid_argument otherwise). With `initial_phase` (FAST-LIO: the first 0.1 s after
/// init) every finite point is inserted with downsampling. `planes` is empty or holds one plane
/// per point. `out` is cleared first.
void plan_map_insertion(std::span<const Eigen::Vector3f> points_w,
                        std::span<const KnnResult> neighbours, const MapInsertionParams& params,
                        bool initial_phase, MapInsertionPlan& out,
                        std::span<const InsertionPlane> planes = {});

struct MapInsertionCounts {
  std::size_t inserted_downsampled = 0;  ///< points the tree kept from with_downsample
  std::size_t inserted_plain = 0;        ///< without_downsample points inserted
};

/// Inserts a plan (plain points first, then the downsampled ones, as FAST-LIO does).
MapInsertionCounts apply_map_insertion(IkdTree& tree, const MapInsertionPlan& plan);

}  // namespace frlio::map
