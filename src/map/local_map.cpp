// FAST-LIO's moving local map cube (see docs/map.md, "Local map cube").
#include "map/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace frlio::map {

std::optional<std::string> LocalMapParams::validate() const {
  std::ostringstream msg;
  if (!(std::isfinite(det_range_m) && det_range_m > 0.0)) {
    msg << "mapping.det_range must be finite and > 0, got " << det_range_m;
  } else if (!(std::isfinite(cube_side_length_m) &&
               cube_side_length_m > 2.0 * kMoveThreshold * det_range_m)) {
    // At L <= 3 D the LiDAR is always within 1.5 D of two opposite faces: the cube would move
    // back and forth every scan and delete live map.
    msg << "mapping.cube_side_length (" << cube_side_length_m
        << ") must be greater than 3 x mapping.det_range (3 x " << det_range_m << " = "
        << 3.0 * det_range_m << ")";
  } else {
    return std::nullopt;
  }
  return msg.str();
}

LocalMap::LocalMap(const LocalMapParams& params) : params_(params) {
  if (const auto err = params_.validate()) throw std::invalid_argument("LocalMap: " + *err);
}

double LocalMap::trigger_distance_m() const {
  return LocalMapParams::kMoveThreshold * params_.det_range_m;
}

double LocalMap::move_distance_m() const {
  const double d = params_.det_range_m;
  return std::max(
      (params_.cube_side_length_m - 2.0 * LocalMapParams::kMoveThreshold * d) * 0.5 * 0.9,
      d * (LocalMapParams::kMoveThreshold - 1.0));
}

LocalMapUpdate LocalMap::update(const Eigen::Vector3d& p_w_l_m) {
  LocalMapUpdate result;
  if (!p_w_l_m.allFinite()) {
    result.status = LocalMapUpdate::Status::kInvalidPosition;
    return result;
  }
  const double half = 0.5 * params_.cube_side_length_m;
  if (!initialized_) {
    cube_ = Eigen::AlignedBox3d(p_w_l_m.array() - half, p_w_l_m.array() + half);
    initialized_ = true;
    result.status = LocalMapUpdate::Status::kInitialized;
    return result;
  }
  const double trigger = trigger_distance_m();
  const double mov = move_distance_m();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const Eigen::AlignedBox3d old = cube_;
  for (int a = 0; a < 3; ++a) {
    const bool near_min = std::abs(p_w_l_m[a] - old.min()[a]) <= trigger;
    const bool near_max = std::abs(p_w_l_m[a] - old.max()[a]) <= trigger;
    if (!near_min && !near_max) continue;
    // The other axes of the region: the old cube (FAST-LIO) or unbounded (half-space).
    Eigen::AlignedBox3f region = old.cast<float>();
    if (params_.delete_half_spaces) {
      region.min().setConstant(-kInf);
      region.max().setConstant(kInf);
    }
    const double shift = near_min ? -mov : mov;  // move toward the LiDAR
    cube_.min()[a] += shift;
    cube_.max()[a] += shift;
    if (near_min) {  // the far side is the max face: drop [new max, old max]
      region.min()[a] = static_cast<float>(cube_.max()[a]);
      region.max()[a] = params_.delete_half_spaces ? kInf : static_cast<float>(old.max()[a]);
    } else {  // drop [old min, new min)
      region.min()[a] = params_.delete_half_spaces ? -kInf : static_cast<float>(old.min()[a]);
      region.max()[a] = static_cast<float>(cube_.min()[a]);
    }
    result.boxes_to_delete.push_back(region);
  }
  result.status = result.boxes_to_delete.empty() ? LocalMapUpdate::Status::kUnchanged
                                                 : LocalMapUpdate::Status::kMoved;
  return result;
}

}  // namespace frlio::map
