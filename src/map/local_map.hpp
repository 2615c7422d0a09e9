// FAST-LIO's local map cube: a cube of side mapping.cube_side_length around the LiDAR that
// moves when the LiDAR nears a face, and the regions to box-delete from the map when it moves.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::map {

struct LocalMapParams {
  double cube_side_length_m = 200.0;  ///< mapping.cube_side_length (L)
  double det_range_m = 40.0;          ///< mapping.det_range (D)
  /// true: delete everything beyond the cube's new face on the side it left (a half-space),
  /// which also evicts points that were outside the old cube; false: FAST-LIO's slab, bounded
  /// by the old cube on the other two axes.
  bool delete_half_spaces = true;

  /// FAST-LIO's MOV_THRESHOLD: the cube moves when the LiDAR is within 1.5 D of a face.
  static constexpr double kMoveThreshold = 1.5;

  /// Empty when usable; otherwise a message naming the bad key(s) and why (L > 3 D, D > 0).
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// What one update did.
struct LocalMapUpdate {
  enum class Status {
    kInitialized,     ///< first position: the cube was centred on it, nothing to delete
    kUnchanged,       ///< the LiDAR is farther than 1.5 D from every face
    kMoved,           ///< the cube moved; delete `boxes_to_delete` from the map
    kInvalidPosition  ///< non-finite position: ignored, the cube stays
  };
  Status status = Status::kUnchanged;
  /// Half-open boxes to pass to IkdTree::delete_box (one per axis the cube moved along).
  std::vector<Eigen::AlignedBox3f> boxes_to_delete;
};

class LocalMap {
 public:
  /// Throws std::invalid_argument when params.validate() fails (caller bug).
  explicit LocalMap(const LocalMapParams& params = {});

  /// Feeds the LiDAR position in the world frame, p_w_l = p_w_i + R_w_i t_i_l.
  LocalMapUpdate update(const Eigen::Vector3d& p_w_l_m);

  [[nodiscard]] bool initialized() const { return initialized_; }
  /// The current cube (meaningless before the first update).
  [[nodiscard]] const Eigen::AlignedBox3d& cube() const { return cube_; }
  /// LiDAR-to-face distance at or below which the cube moves: 1.5 D.
  [[nodiscard]] double trigger_distance_m() const;
  /// How far the cube moves along an offending axis: max((L - 3 D) 0.45, 0.5 D).
  [[nodiscard]] double move_distance_m() const;
  [[nodiscard]] const LocalMapParams& params() const { return params_; }

 private:
  LocalMapParams params_;
  bool initialized_ = false;
  Eigen::AlignedBox3d cube_;
};

}  // namespace frlio::map
