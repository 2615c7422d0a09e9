// Incremental k-d tree with ikd-Tree's operations: on-tree downsampled insertion, lazy (box)
// deletion, partial rebuild on balance/deletion criteria, bounded k-NN. Single writer.
//
// Hand-written from the ikd-Tree description in docs/map.md (no Debian library offers an
// incremental k-d tree with lazy deletion and on-tree downsampling; nanoflann is static).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::map {

struct IkdTreeParams {
  double delete_criterion = 0.5;    ///< rebuild when invalid/size exceeds this (α_del)
  double balance_criterion = 0.6;   ///< rebuild when a side holds more than this share (α_bal)
  float downsample_voxel_m = 0.5f;  ///< voxel side for add_points(..., downsample = true)
  /// Downsampled insertion into a voxel that already holds a point keeps what is there (the
  /// voxel's first point). false: ikd-Tree, where the point nearest the voxel centre wins.
  bool downsample_keeps_existing = false;
  std::size_t min_rebuild_size = 10;

  /// Largest accepted min_rebuild_size: bounds the depth (and the recursion) of the tree.
  static constexpr std::size_t kMaxMinRebuildSize = 1024;

  /// Empty when usable; otherwise a message naming the bad key and why.
  [[nodiscard]] std::optional<std::string> validate() const;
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

/// Shape statistics (tests, benchmarks, logging).
struct IkdTreeStats {
  std::size_t valid_points = 0;  ///< size()
  std::size_t stored_nodes = 0;  ///< points stored in the tree, lazily deleted ones included
  /// Longest root-to-leaf path of the equivalent point-per-node tree (0: empty): a leaf
  /// bucket of n points counts as the ceil(log2(n + 1)) levels of a balanced subtree of n.
  std::size_t depth = 0;
  std::size_t leaf_buckets = 0;    ///< leaf buckets (internal nodes hold one point each)
  std::size_t rebuilds = 0;        ///< partial rebuilds since construction
  std::size_t rebuilt_points = 0;  ///< points re-laid by those rebuilds
  std::size_t memory_bytes = 0;    ///< heap held by the node pool and scratch buffers
};

/// Every operation is deterministic: the same sequence of calls gives the same tree and the
/// same query results. Writers (build, add_points, delete_*, restore_box) must come from one
/// thread; knn()/box_search()/flatten()/size() are const and may run concurrently with each
/// other (each caller with its own output) while no writer runs. Non-finite input points are
/// ignored. A moved-from tree may only be destroyed or assigned to.
class IkdTree {
 public:
  /// Throws std::invalid_argument when params.validate() fails (caller bug).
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
  /// Lazily deletes every valid point exactly equal to one of `points` (duplicates included).
  /// Returns points deleted.
  std::size_t delete_points(std::span<const Eigen::Vector3f> points);
  /// Brings back points of [min, max) removed by delete_box/delete_points that no rebuild has
  /// physically dropped yet. Points removed by downsampling are never brought back.
  /// Returns points restored.
  std::size_t restore_box(const Eigen::AlignedBox3f& box);
  /// k nearest valid points within max_dist_m (<= 0: unbounded), nearest first. Equal
  /// distances are ordered by the coordinates (x, then y, then z; -0 before +0), so the result
  /// depends only on the valid points and the query, never on the tree's layout or history.
  void knn(const Eigen::Vector3f& query, int k, float max_dist_m, KnnResult& out) const;
  /// Appends every valid point inside the half-open box [min, max) to `out`.
  void box_search(const Eigen::AlignedBox3f& box, std::vector<Eigen::Vector3f>& out) const;
  /// Number of valid (not deleted) points.
  [[nodiscard]] std::size_t size() const;
  /// Every valid point (for map export).
  [[nodiscard]] std::vector<Eigen::Vector3f> flatten() const;
  /// Points restore_box() could still bring back (lazily deleted, not by downsampling).
  [[nodiscard]] std::vector<Eigen::Vector3f> restorable_points() const;
  [[nodiscard]] IkdTreeStats stats() const;
  [[nodiscard]] const IkdTreeParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace frlio::map
