// Incremental k-d tree with ikd-Tree's operations: on-tree downsampled insertion, lazy (box)
// deletion, partial rebuild on balance/deletion criteria, bounded k-NN. Single writer.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::map {

struct IkdTreeParams {
  double delete_criterion = 0.5;   ///< rebuild when invalid/size exceeds this (α_del)
  double balance_criterion = 0.6;  ///< rebuild when a side holds more than this share (α_bal)
  float downsample_voxel_m = 0.5f; ///< voxel side for add_points(..., downsample = true)
  std::size_t min_rebuild_size = 10;
};

/// Result of a k-NN query, nearest first.
struct KnnResult {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> sq_dist_m2;
  void clear() {
    points.clear();
    sq_dist_m2.clear();
  }
};

class IkdTree {
 public:
  explicit IkdTree(const IkdTreeParams& params = {});
  ~IkdTree();
  IkdTree(IkdTree&&) noexcept;
  IkdTree& operator=(IkdTree&&) noexcept;
  IkdTree(const IkdTree&) = delete;
  IkdTree& operator=(const IkdTree&) = delete;

  /// Replaces the content with a balanced tree over `points`.
  void build(std::span<const Eigen::Vector3f> points);
  /// Inserts points; with `downsample`, keeps per voxel the point nearest the voxel centre.
  /// Returns how many points were inserted.
  std::size_t add_points(std::span<const Eigen::Vector3f> points, bool downsample);
  /// Lazily deletes every point inside the half-open box [min, max). Returns points deleted.
  std::size_t delete_box(const Eigen::AlignedBox3f& box);
  /// k nearest valid points within max_dist_m (<= 0: unbounded), nearest first.
  void knn(const Eigen::Vector3f& query, int k, float max_dist_m, KnnResult& out) const;
  /// Number of valid (not deleted) points.
  [[nodiscard]] std::size_t size() const;
  /// Every valid point (for map export).
  [[nodiscard]] std::vector<Eigen::Vector3f> flatten() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace frlio::map
