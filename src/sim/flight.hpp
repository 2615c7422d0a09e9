// A simulated flight: configuration, the streaming generator (for long runs and bag output) and
// simulate(), the in-memory API other modules' tests use.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/sensor_types.hpp"
#include "sim/faults.hpp"
#include "sim/imu_model.hpp"
#include "sim/mid360.hpp"
#include "sim/scenes.hpp"
#include "sim/trajectory.hpp"

namespace frlio::sim {

/// Motion-capture rigid body on the drone (pose of frame m published on /mocap/pose).
struct MocapConfig {
  double rate_hz = 100.0;
  Eigen::Vector3d t_i_m_m{-0.015, 0.01, 0.065};  ///< marker body origin in the IMU frame
  double position_sigma_m = 0.0003;              ///< per axis
  double rotation_sigma_rad = 1.0e-4;            ///< per axis (small-angle)
  bool noise = true;
};

struct FlightConfig {
  std::string scene = "arena";
  std::string trajectory = "figure8";
  double duration_s = 20.0;
  uint64_t seed = 1;
  int64_t start_time_ns = 1'700'000'000'000'000'000;  ///< epoch time of the flight start
  double lidar_message_rate_hz = 100.0;  ///< 100 (packets) or 10 (scans); must divide 100 Hz
  Mid360Config lidar;
  bool lidar_noise = true;
  ImuModelConfig imu;
  MocapConfig mocap;
  FaultConfig faults;

  /// Every stochastic element off (exact measurements): for self-checks.
  void make_ideal();
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Ground truth at any time (IMU frame), plus the fixed frames.
class GroundTruth {
 public:
  GroundTruth(std::shared_ptr<const SceneSpec> scene, std::shared_ptr<const Trajectory> trajectory,
              int64_t start_ns, Eigen::Isometry3d T_i_l, Eigen::Isometry3d T_i_m);
  /// State at absolute time t_ns (the IMU clock).
  [[nodiscard]] TruthState at(int64_t t_ns) const;
  [[nodiscard]] Eigen::Isometry3d T_w_i(int64_t t_ns) const;
  [[nodiscard]] const Eigen::Isometry3d& T_i_l() const { return T_i_l_; }
  [[nodiscard]] const Eigen::Isometry3d& T_i_m() const { return T_i_m_; }
  [[nodiscard]] const Scene& scene() const { return scene_->scene; }
  [[nodiscard]] const FlightVolume& volume() const { return scene_->volume; }
  [[nodiscard]] const Trajectory& trajectory() const { return *trajectory_; }
  [[nodiscard]] int64_t start_ns() const { return start_ns_; }
  /// The body is at rest until this absolute time.
  [[nodiscard]] int64_t static_until_ns() const;

 private:
  std::shared_ptr<const SceneSpec> scene_;
  std::shared_ptr<const Trajectory> trajectory_;
  int64_t start_ns_;
  Eigen::Isometry3d T_i_l_, T_i_m_;
};

/// One mocap pose of the marker body m in the world frame.
struct MocapSample {
  int64_t t_ns = 0;
  Eigen::Vector3d p_w_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_m = Eigen::Quaterniond::Identity();
};

/// Time span of LiDAR firing slots a message covers: [start_ns, end_ns), true (IMU) clock.
struct LidarWindow {
  int64_t start_ns = 0;
  int64_t end_ns = 0;
};

/// A LiDAR message with the window it covers.
struct LidarMessage {
  core::LidarPacket packet;
  LidarWindow window;
};

/// Everything produced during one 10 ms step, in receive order per topic, faults applied.
struct SimStep {
  int64_t step_start_ns = 0;
  std::vector<Received<core::ImuSample>> imu;
  std::vector<Received<LidarMessage>> lidar;
  std::vector<Received<MocapSample>> mocap;
};

/// Generates a flight step by step with bounded memory.
class FlightGenerator {
 public:
  explicit FlightGenerator(const FlightConfig& config);
  ~FlightGenerator();
  FlightGenerator(const FlightGenerator&) = delete;
  FlightGenerator& operator=(const FlightGenerator&) = delete;

  /// Fills the next step; returns false when the flight is over (step is then empty).
  bool next(SimStep& step);
  [[nodiscard]] double progress() const;  ///< 0..1
  [[nodiscard]] const GroundTruth& truth() const;
  [[nodiscard]] const FlightConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A whole flight in memory. Vectors are in receive order (with reorder faults not sorted by
/// stamp); *_receive_ns are the bag log times of the same index.
struct SimulatedFlight {
  FlightConfig config;
  std::vector<core::ImuSample> imu;  ///< acc in g unless config.imu.acc_in_g is false
  std::vector<int64_t> imu_receive_ns;
  std::vector<core::LidarPacket> lidar;  ///< points in the LiDAR frame, absolute t_ns
  std::vector<LidarWindow> lidar_windows;
  std::vector<int64_t> lidar_receive_ns;
  std::vector<MocapSample> mocap;
  std::vector<int64_t> mocap_receive_ns;
  std::shared_ptr<const GroundTruth> truth;
};

/// Runs a flight in memory (10-20 s flights take well under a second or two in Release).
/// `progress` (optional) is called with 0..1 about every simulated second.
SimulatedFlight simulate(const FlightConfig& config,
                         const std::function<void(double)>& progress = nullptr);

}  // namespace frlio::sim
