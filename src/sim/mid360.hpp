// Livox Mid-360 model: non-repetitive 4-line scan pattern, range/reflectivity/incidence return
// model, per-point capture times and true motion distortion.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/sensor_types.hpp"
#include "sim/random.hpp"
#include "sim/scene.hpp"
#include "sim/trajectory.hpp"

namespace frlio::sim {

/// Scan pattern and return model. Defaults follow the Mid-360 data sheet; the pattern is ours
/// (docs/sim.md): 4 heads 90° apart on a head rotating at `azimuth_rate_hz`, each sweeping
/// elevation with a triangle wave at its own, mutually incommensurate rate.
struct Mid360Config {
  double points_per_second = 200000.0;
  double elevation_min_deg = -7.0;
  double elevation_max_deg = 52.0;
  double azimuth_rate_hz = 9.9713;
  std::array<double, 4> elevation_rate_hz{1403.17, 1459.61, 1511.29, 1567.83};
  double min_range_m = 0.1;
  double max_range_m = 40.0;         ///< at ≥ 10 % reflectivity
  double max_range_bright_m = 70.0;  ///< at ≥ bright_reflectivity
  double bright_reflectivity = 80.0;
  double max_incidence_deg = 85.0;  ///< returns beyond this incidence angle are lost
  double range_noise_sigma_m = 0.02;
  /// LiDAR pose in the IMU frame: p_i = R_i_l p_l + t_i_l.
  Eigen::Vector3d t_i_l_m{-0.011, -0.02329, 0.04412};
  Eigen::Matrix3d R_i_l = Eigen::Matrix3d::Identity();

  /// Slot period: one firing every 1e9 / points_per_second ns, lines interleaved 0,1,2,3,0,...
  [[nodiscard]] int64_t slot_period_ns() const;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Unit direction of firing slot `slot` (slot time = slot · slot_period) in the LiDAR frame.
Eigen::Vector3d mid360_direction(const Mid360Config& config, int64_t slot, uint8_t& line);

/// Maximum range for an apparent reflectivity (percent): ∝ sqrt(ρ) below 10 %, 40 m up to
/// `bright_reflectivity`, 70 m above.
double mid360_max_range(const Mid360Config& config, double apparent_reflectivity);

/// Generates the returns of firing slots [slot_begin, slot_end). Point times are absolute:
/// t_ns = start_ns + slot · slot_period + stamp_offset_ns (a LiDAR clock offset fault).
class Mid360 {
 public:
  Mid360(Mid360Config config, const Scene& scene, const Trajectory& trajectory, int64_t start_ns,
         bool noise, uint64_t seed);

  void generate(int64_t slot_begin, int64_t slot_end, int64_t stamp_offset_ns,
                std::vector<core::LidarPoint>& out);
  [[nodiscard]] const Mid360Config& config() const { return config_; }
  /// First slot whose time is ≥ start_ns + t_rel_ns.
  [[nodiscard]] int64_t slot_at_or_after(int64_t t_rel_ns) const;

 private:
  Mid360Config config_;
  const Scene& scene_;
  const Trajectory& trajectory_;
  int64_t start_ns_;
  int64_t period_ns_;
  bool noise_;
  RandomStream rng_;
};

}  // namespace frlio::sim
