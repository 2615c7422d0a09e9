// The IMU-propagated trajectory over one scan and the backward deskew of points to scan end.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/imu_model.hpp"
#include "core/nav_state.hpp"
#include "core/sensor_types.hpp"

namespace frlio::core {

/// One propagation interval starting at t0_ns: the state there and the input held over it.
struct TrajectorySegment {
  int64_t t0_ns = 0;
  Eigen::Matrix3d R_w_i = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_w_i = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_i = Eigen::Vector3d::Zero();  ///< bias-corrected body rate, rad/s
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();      ///< world acceleration R(a − b_a) + g
};

/// Piecewise trajectory of `integrate` steps. pose_at(t) evaluates the same discrete model over
/// the partial interval, so it equals the propagated state at every IMU stamp and at scan end
/// and is exact for points at any time, including scan start and IMU stamps.
class ScanTrajectory {
 public:
  void clear() { segments_.clear(); }
  /// Appends the interval that starts at state x with input u (segments in time order).
  void push(const NavState& x, const ImuInput& u);
  [[nodiscard]] bool empty() const { return segments_.empty(); }
  [[nodiscard]] std::span<const TrajectorySegment> segments() const { return segments_; }
  /// Index of the segment holding t (first for earlier times, last for later ones), searched
  /// forward from `hint` (points are time sorted, so deskew is linear overall).
  [[nodiscard]] std::size_t segment_index(int64_t t_ns, std::size_t hint = 0) const;
  /// Pose at t_ns (extrapolated with the first/last segment outside the covered span).
  void pose_at(int64_t t_ns, std::size_t segment, Eigen::Matrix3d& R_w_i,
               Eigen::Vector3d& p_w_i) const;

 private:
  std::vector<TrajectorySegment> segments_;
};

/// Re-expresses every point (LiDAR frame at its own time) in the LiDAR frame at the end state:
/// p_l' = R_i_lᵀ (R_eᵀ (R_τ (R_i_l p_l + t_i_l) + p_τ − p_e) − t_i_l). Non-finite points are
/// skipped; `out` is cleared first. Returns the number of points skipped.
std::size_t deskew_to_end(std::span<const LidarPoint> points, const ScanTrajectory& trajectory,
                          const NavState& end_state, std::vector<Eigen::Vector3f>& out);

}  // namespace frlio::core
