// The gravity-aligned output frame. Init levels the map frame with the accelerometer's mean, so
// the map is tilted by the accelerometer bias / g (a few mrad; 10 mrad at 0.1 m/s²). The filter
// learns that bias and the gravity direction g_w in the map frame as the vehicle moves; outputs
// rotated by level_rotation(g_w) are then gravity-aligned (z up), as PX4 expects, whatever the
// map's own tilt. The map, the estimator and the propagation stay in the map frame.
#pragma once

#include <Eigen/Core>

namespace frlio::flight {

/// The smallest rotation W with W·g_w ∥ (0, 0, −1): its axis is horizontal, so the heading is
/// kept. Identity for a level (or zero, or non-finite) g_w.
[[nodiscard]] Eigen::Matrix3d level_rotation(const Eigen::Vector3d& g_w);

}  // namespace frlio::flight
