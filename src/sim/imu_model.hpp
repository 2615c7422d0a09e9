// Mid-360 built-in 6-axis IMU model: 200 Hz sampling with jitter, white noise, bias random walk,
// turn-on bias, saturation and rotor vibration evaluated at the sample instants (so it aliases).
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "core/sensor_types.hpp"
#include "sim/random.hpp"
#include "sim/trajectory.hpp"

namespace frlio::sim {

/// Defaults: a BMI088-class consumer MEMS IMU (docs/sim.md lists the sources of each value).
struct ImuModelConfig {
  double rate_hz = 200.0;
  double jitter_sigma_s = 20e-6;       ///< Gaussian jitter of the sample instants (clamped ±40 %)
  bool acc_in_g = true;                ///< publish acceleration in g (Livox driver) or m/s²
  double gyro_noise_density = 2.4e-4;  ///< rad/s/√Hz (0.014 °/s/√Hz)
  double acc_noise_density = 1.7e-3;   ///< m/s²/√Hz (175 µg/√Hz)
  double gyro_bias_random_walk = 2.0e-5;   ///< rad/s²/√Hz
  double acc_bias_random_walk = 2.0e-4;    ///< m/s³/√Hz
  double gyro_turn_on_bias_sigma = 0.005;  ///< rad/s per axis, drawn once per seed
  double acc_turn_on_bias_sigma = 0.05;    ///< m/s² per axis, drawn once per seed
  double gyro_saturation_rad_s = 34.9;     ///< ±2000 °/s
  double acc_saturation_m_s2 = 156.9;      ///< ±16 g
  /// Rotor vibration: 4 rotors at these shaft rates, each with a 1st and 2nd harmonic (so the
  /// content lies in 100-300 Hz); amplitudes are the peak of the sum's largest axis (body z).
  std::array<double, 4> rotor_hz{118.3, 121.7, 124.9, 127.2};
  double vibration_acc_m_s2 = 1.0;     ///< peak per rotor-harmonic, mostly along body z
  double vibration_gyro_rad_s = 0.01;  ///< peak per rotor-harmonic
  double second_harmonic_ratio = 0.6;  ///< 2nd-harmonic amplitude / 1st
  bool noise = true;                   ///< white noise, bias walk, turn-on bias, jitter
  bool vibration = true;

  [[nodiscard]] int64_t period_ns() const;
  void validate() const;
};

/// Stateful sampler (bias random walk): call sample() for k = 0, 1, 2, ... in order.
class ImuModel {
 public:
  ImuModel(ImuModelConfig config, const Trajectory& trajectory, int64_t start_ns, uint64_t seed);

  /// Sample k: measured at nominal time start + k·period (+ jitter), stamped with its instant.
  core::ImuSample sample(int64_t k);
  /// Noise-free measurement (gyro rad/s, specific force m/s²) at t_s, without vibration.
  void ideal(double t_s, Eigen::Vector3d& gyro, Eigen::Vector3d& specific_force) const;
  /// Vibration added at t_s (aliasing: evaluated only at the instants sampled).
  void vibration(double t_s, Eigen::Vector3d& gyro, Eigen::Vector3d& acc) const;

  [[nodiscard]] const Eigen::Vector3d& gyro_bias() const { return b_g_; }
  [[nodiscard]] const Eigen::Vector3d& acc_bias() const { return b_a_; }
  [[nodiscard]] const ImuModelConfig& config() const { return config_; }

 private:
  ImuModelConfig config_;
  const Trajectory& trajectory_;
  int64_t start_ns_;
  RandomStream noise_rng_, jitter_rng_;
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero(), b_a_ = Eigen::Vector3d::Zero();
  int64_t next_k_ = 0;
  struct Harmonic {
    double freq_hz;
    double phase_rad;
    Eigen::Vector3d acc_dir, gyro_dir;  // amplitude vectors
  };
  std::array<Harmonic, 8> harmonics_{};
};

}  // namespace frlio::sim
