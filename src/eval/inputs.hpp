// Loading estimates and ground truth from TUM files, CSV files and bags (see docs/eval.md).
#pragma once

#include <string>
#include <vector>

#include "eval/types.hpp"

namespace frlio::eval {

/// Where an estimate comes from.
struct EstimateSource {
  std::string path;   ///< TUM file, or a bag (rosbag2 dir, .db3, .mcap, ROS 1 .bag)
  std::string label;  ///< empty: file stem (+ topic)
  std::string topic;  ///< bag topic (empty: the only nav_msgs/Odometry, PoseStamped or Path topic)
  /// Optional CSV with body velocity: time (t | t_s seconds, or t_ns), vx vy vz (filtered),
  /// optional vx_raw vy_raw vz_raw (unfiltered) and recv_t | recv_t_ns (receive/wall time).
  std::string velocity_csv;
};

/// Where the ground truth comes from.
struct GroundTruthSource {
  std::string path;          ///< TUM file or bag with geometry_msgs/PoseStamped (mocap) / Odometry
  std::string topic;         ///< bag topic (empty: the only pose-like topic)
  std::string velocity_csv;  ///< optional simulator truth CSV (columns: docs/eval.md)
};

/// Reads a TUM file (strict; throws io::FileError with file:line).
std::vector<PoseSample> load_tum_poses(const std::string& path);

/// Loads an estimate. Throws std::runtime_error (io::FileError, io::BagError) naming the file.
/// For Odometry topics, twist.linear fills `velocity` (body frame, child_frame_id) and the bag's
/// receive times fill `receive_stamps_ns`; header stamps fill `header_stamps_ns`.
Estimate load_estimate(const EstimateSource& source);

/// Loads ground truth; stamps must increase (mocap bags are sorted by stamp, duplicates dropped).
GroundTruth load_ground_truth(const GroundTruthSource& source);

/// Simulator truth CSV → samples (aliases accepted; see docs/eval.md). Throws naming the column.
std::vector<TrueVelocitySample> load_true_velocity_csv(const std::string& path);

/// Estimate velocity CSV into `est` (velocity, velocity_raw, receive_stamps_ns).
void load_estimate_velocity_csv(const std::string& path, Estimate& est);

/// True when `path` looks like a bag (directory, .db3, .mcap, .bag) rather than a TUM file.
bool is_bag_path(const std::string& path);

/// True when this build can read bags (the io bag and codec libraries were available).
bool bag_inputs_supported();

}  // namespace frlio::eval
