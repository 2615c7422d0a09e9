// The simulator's built-in scenes (arena, warehouse, corridor) and the volume each allows flying
// in.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/scene.hpp"

namespace frlio::sim {

/// Box the trajectories are scaled into (world frame, z up) and the IMU height when landed.
struct FlightVolume {
  Eigen::Vector3d center_w = Eigen::Vector3d(0, 0, 1.5);
  Eigen::Vector3d half_extent_m = Eigen::Vector3d(2, 1, 0.5);
  double ground_z_m = 0.12;  ///< IMU height standing on the floor (landing gear)
};

struct SceneSpec {
  Scene scene;
  FlightVolume volume;
};

/// Names accepted by make_scene().
std::vector<std::string> scene_names();
/// Builds a named scene. Throws std::invalid_argument for an unknown name.
SceneSpec make_scene(const std::string& name);

}  // namespace frlio::sim
