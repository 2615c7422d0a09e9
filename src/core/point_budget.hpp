// Bounded registration cost: at most max_points of a scan's downsampled points enter the k-NN
// and the update. The points that go first are those the filter is short of — where the surfaces
// remembered from the last scans face its least constrained direction, or where nothing is known
// yet (new ground); the surplus elsewhere (walls seen a thousand times over) is thinned
// uniformly. docs/estimator.md §Point budget.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/surface_memory.hpp"

namespace frlio::core {

struct PointBudgetCounts {
  int essential = 0;  ///< unknown cells or surfaces facing the weak axis
  int surplus = 0;    ///< the rest (other surfaces, cells where no plane fitted)
  int kept = 0;
};

class PointBudget {
 public:
  /// Indices (ascending) of the points of points_l (LiDAR frame) to register, seen from the
  /// prior pose (R_w_l, t_w_l). max_points <= 0 or a scan within the budget keeps every point. A
  /// surface faces weak_axis_w when |n·axis| >= facing_cos (0.5: within 60°); a zero axis means
  /// z. Allocation-free once warm.
  PointBudgetCounts select(std::span<const Eigen::Vector3f> points_l, const Eigen::Matrix3d& R_w_l,
                           const Eigen::Vector3d& t_w_l, const SurfaceMemory& memory,
                           const Eigen::Vector3d& weak_axis_w, int max_points, double facing_cos,
                           std::vector<uint32_t>& out);

 private:
  std::vector<uint32_t> essential_, surplus_, kept_surplus_;
};

}  // namespace frlio::core
