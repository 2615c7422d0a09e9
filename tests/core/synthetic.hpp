// Test fixtures: an analytic room (box interior + a pillar) ray-cast exactly, a smooth
// trajectory with numerically differentiated IMU readings, and scan/IMU streams from them.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/sensor_types.hpp"

namespace frlio::core::test {

/// Room [−3,3]×[−4,4]×[0,3.5] with an inner box (pillar) and a slanted block; range to the
/// first surface along a ray from inside, or −1.
double cast_room(const Eigen::Vector3d& o_w, const Eigen::Vector3d& d_w);

/// World pose of the IMU at time t (seconds since start).
struct Pose {
  Eigen::Matrix3d R_w_i = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_w_i = Eigen::Vector3d::Zero();
};
using TrajectoryFn = std::function<Pose(double t_s)>;

/// Static for `static_s`, then a smooth (C² onset) 3-D wobble with yaw sweep.
TrajectoryFn wobble_trajectory(double static_s, double amplitude = 1.0);

struct SyntheticConfig {
  int64_t t0_ns = 1'000'000'000'000;
  double imu_rate_hz = 200.0;
  double acc_unit_scale = 1.0;  ///< raw = m/s² / scale (9.80665 for an IMU in g)
  double scan_period_s = 0.1;
  int points_per_scan = 4000;
  double range_noise_m = 0.0;
  uint64_t seed = 1;
  Eigen::Matrix3d R_i_l = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_i_l = Eigen::Vector3d(-0.011, -0.02329, 0.04412);
};

/// IMU samples at imu_rate over [0, duration] (noise-free, exact derivatives to ~1e-8).
std::vector<ImuSample> make_imu(const TrajectoryFn& traj, double duration_s,
                                const SyntheticConfig& cfg);
/// One scan over [t_start, t_start + period): points in the LiDAR frame at their own time,
/// Mid-360-like field of view (360° × [−7°, 52°]) on a low-discrepancy pattern.
LidarScan make_scan(const TrajectoryFn& traj, double t_start_s, const SyntheticConfig& cfg,
                    int scan_index);

}  // namespace frlio::core::test
