// The trajectory (nav_msgs/Path content) at a throttled rate with a bounded length, built off the
// IMU thread: serialising a growing path never delays an IMU-rate output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::runtime {

struct PathPose {
  int64_t t_ns = 0;
  Eigen::Vector3d p_w_i = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i = Eigen::Quaterniond::Identity();
};

class PathBuilder {
 public:
  /// rate_hz: poses appended at most this often; max_poses: oldest dropped beyond it.
  PathBuilder(double rate_hz, std::size_t max_poses)
      : period_ns_(rate_hz > 0 ? static_cast<int64_t>(1e9 / rate_hz) : 0), max_poses_(max_poses) {}

  /// Offers the newest pose; returns true when it was appended (a new Path should be published).
  bool offer(const PathPose& pose) {
    if (!poses_.empty() && pose.t_ns < poses_.back().t_ns + period_ns_) return false;
    poses_.push_back(pose);
    if (poses_.size() > max_poses_) poses_.pop_front();
    return true;
  }
  [[nodiscard]] const std::deque<PathPose>& poses() const { return poses_; }

 private:
  int64_t period_ns_;
  std::size_t max_poses_;
  std::deque<PathPose> poses_;
};

}  // namespace frlio::runtime
