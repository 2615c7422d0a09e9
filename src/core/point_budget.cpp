// Point budget selection; see point_budget.hpp.
#include "core/point_budget.hpp"

#include <algorithm>
#include <cmath>

namespace frlio::core {
namespace {

// Appends `take` of the `from` indices, spread evenly over their order (a Bresenham stride).
void take_evenly(const std::vector<uint32_t>& from, std::size_t take, std::vector<uint32_t>& out) {
  const std::size_t m = from.size();
  if (take >= m) {
    out.insert(out.end(), from.begin(), from.end());
    return;
  }
  for (std::size_t i = 0; i < m; ++i) {
    if ((i + 1) * take / m > i * take / m) out.push_back(from[i]);
  }
}

}  // namespace

PointBudgetCounts PointBudget::select(std::span<const Eigen::Vector3f> points_l,
                                      const Eigen::Matrix3d& R_w_l, const Eigen::Vector3d& t_w_l,
                                      const SurfaceMemory& memory,
                                      const Eigen::Vector3d& weak_axis_w, int max_points,
                                      double facing_cos, std::vector<uint32_t>& out) {
  out.clear();
  const std::size_t n = points_l.size();
  if (max_points <= 0 || n <= static_cast<std::size_t>(max_points)) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<uint32_t>(i));
    return {static_cast<int>(n), 0, static_cast<int>(n)};
  }
  const Eigen::Vector3f axis = weak_axis_w.norm() > 0.5
                                   ? Eigen::Vector3f(weak_axis_w.normalized().cast<float>())
                                   : Eigen::Vector3f::UnitZ();
  essential_.clear();
  surplus_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p_w = (R_w_l * points_l[i].cast<double>() + t_w_l).cast<float>();
    const SurfaceMemory::Cell c = memory.lookup(p_w);
    const bool is_essential =
        c.kind == SurfaceMemory::CellKind::kUnknown ||
        (c.kind == SurfaceMemory::CellKind::kPlane && std::abs(c.normal.dot(axis)) >= facing_cos);
    (is_essential ? essential_ : surplus_).push_back(static_cast<uint32_t>(i));
  }
  const auto budget = static_cast<std::size_t>(max_points);
  if (essential_.size() >= budget) {
    take_evenly(essential_, budget, out);
  } else {
    kept_surplus_.clear();
    take_evenly(surplus_, budget - essential_.size(), kept_surplus_);
    out.resize(essential_.size() + kept_surplus_.size());
    std::merge(essential_.begin(), essential_.end(), kept_surplus_.begin(), kept_surplus_.end(),
               out.begin());
  }
  return {static_cast<int>(essential_.size()), static_cast<int>(surplus_.size()),
          static_cast<int>(out.size())};
}

}  // namespace frlio::core
