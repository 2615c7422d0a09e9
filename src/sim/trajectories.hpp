// The simulator's named trajectories (hover, figure8, yaw_sweep, aggressive, takeoff_land), scaled
// into a scene's flight volume.
#pragma once

#include <string>
#include <vector>

#include "sim/scenes.hpp"
#include "sim/trajectory.hpp"

namespace frlio::sim {

/// Seconds of exact rest at the start of every trajectory.
inline constexpr double kStaticDuration_s = 2.5;
/// Duration of the smooth-step blend from rest into motion.
inline constexpr double kBlendDuration_s = 2.0;

std::vector<std::string> trajectory_names();
/// Builds a named trajectory inside `volume`; `duration_s` places the landing of takeoff_land.
/// Throws std::invalid_argument for an unknown name or a duration too short for the manoeuvre.
Trajectory make_trajectory(const std::string& name, const FlightVolume& volume, double duration_s);

}  // namespace frlio::sim
