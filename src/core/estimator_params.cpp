// EstimatorParams::validate: names the first bad key (FAST-LIO key names where they exist).
#include "core/estimator_params.hpp"

#include <cmath>
#include <string>

#include <Eigen/LU>

namespace frlio::core {
namespace {

bool finite_positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
bool finite_non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

std::string EstimatorParams::validate() const {
  const ImuNoiseParams& n = imu_noise;
  if (!finite_non_negative(n.acc_cov)) return "mapping.acc_cov: must be finite and >= 0";
  if (!finite_non_negative(n.gyr_cov)) return "mapping.gyr_cov: must be finite and >= 0";
  if (!finite_non_negative(n.b_acc_cov)) return "mapping.b_acc_cov: must be finite and >= 0";
  if (!finite_non_negative(n.b_gyr_cov)) return "mapping.b_gyr_cov: must be finite and >= 0";
  if (!extrinsic.t_i_l_m.allFinite()) return "mapping.extrinsic_T: must be finite";
  const Eigen::Matrix3d& R = extrinsic.R_i_l;
  if (!R.allFinite() || !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      R.determinant() < 0.0) {
    return "mapping.extrinsic_R: must be a rotation matrix (orthonormal, det +1)";
  }
  if (!finite_positive(init.duration_s)) return "init.duration_s: must be > 0";
  if (init.min_samples < 2) return "init.min_samples: must be >= 2";
  if (!finite_positive(init.max_gyro_std_rad_s)) return "init.max_gyro_std_rad_s: must be > 0";
  if (!finite_positive(init.max_acc_std_ratio)) return "init.max_acc_std_ratio: must be > 0";
  if (!finite_positive(init.motion_block_s) || init.motion_block_s > init.duration_s)
    return "init.motion_block_s: must be > 0 and at most init.duration_s";
  if (!finite_positive(init.max_gyro_bias_rad_s)) return "init.max_gyro_bias_rad_s: must be > 0";
  if (!finite_positive(init.gravity_m_s2)) return "init.gravity_m_s2: must be > 0";
  const StandstillParams& hold = init.standstill;
  if (!finite_positive(hold.velocity_sigma_m_s))
    return "init.standstill_velocity_sigma_m_s: must be > 0";
  if (!finite_positive(hold.max_gyro_change_rad_s))
    return "init.standstill_max_gyro_change_rad_s: must be > 0";
  if (!finite_positive(hold.max_acc_change_m_s2))
    return "init.standstill_max_acc_change_m_s2: must be > 0";
  if (!finite_positive(hold.max_displacement_m))
    return "init.standstill_max_displacement_m: must be > 0";
  if (max_iteration < 0 || max_iteration > 100) return "mapping.max_iteration: must be in [0, 100]";
  if (!finite_positive(filter_size_surf_m)) return "mapping.filter_size_surf: must be > 0";
  if (!finite_positive(filter_size_map_m)) return "mapping.filter_size_map: must be > 0";
  if (!finite_positive(det_range_m)) return "mapping.det_range: must be > 0";
  if (!finite_positive(cube_side_length_m)) return "mapping.cube_side_length: must be > 0";
  if (!(cube_side_length_m > 3.0 * det_range_m)) {
    return "mapping.cube_side_length: must exceed 3·mapping.det_range, else the local cube "
           "oscillates and deletes the map around the sensor";
  }
  if (!finite_positive(laser_point_cov)) return "mapping.laser_point_cov: must be > 0";
  if (num_neighbors < 3 || num_neighbors > 16) return "mapping.num_neighbors: must be in [3, 16]";
  if (!finite_positive(max_neighbor_sq_dist_m2)) return "mapping.max_neighbor_sq_dist: must be > 0";
  if (max_registration_points < 0 || max_registration_points > 10000000) {
    return "mapping.max_registration_points: must be in [0, 1e7] (0: no budget)";
  }
  if (max_registration_points > 0 && max_registration_points < 2 * num_neighbors) {
    return "mapping.max_registration_points: must be 0 or at least 2 x num_neighbors";
  }
  if (!(point_budget_warmup_s >= 0.0 && point_budget_warmup_s <= 3600.0)) {
    return "mapping.point_budget_warmup: must be in [0, 3600] s";
  }
  if (!(surface_memory_cell_m >= 0.05 && surface_memory_cell_m <= 10.0)) {
    return "mapping.surface_memory_cell: must be in [0.05, 10] m";
  }
  if (!finite_positive(plane_threshold_m)) return "mapping.plane_threshold: must be > 0";
  if (!finite_positive(convergence_eps)) return "mapping.convergence_eps: must be > 0";
  if (!std::isfinite(time_offset_lidar_to_imu_s) || std::abs(time_offset_lidar_to_imu_s) > 10.0) {
    return "common.time_offset_lidar_to_imu: must be finite and within ±10 s";
  }
  const InitialCovarianceParams& c = initial_cov;
  for (double v : {c.pos_var, c.rot_var, c.R_i_l_var, c.t_i_l_var, c.vel_var, c.b_g_var, c.b_a_var,
                   c.grav_var}) {
    if (!finite_positive(v)) return "initial_cov: every variance must be > 0";
  }
  if (!finite_positive(residual_gate_factor)) return "mapping.residual_gate_factor: must be > 0";
  if (!finite_non_negative(init_insert_time_s)) return "mapping.init_insert_time: must be >= 0";
  if (!finite_non_negative(max_imu_gap_s)) return "mapping.max_imu_gap: must be >= 0";
  if (!finite_non_negative(degeneracy_min_facing_information)) {
    return "mapping.degeneracy_min_facing_information: must be >= 0";
  }
  if (!finite_non_negative(degeneracy_min_eig_position) ||
      !finite_non_negative(degeneracy_min_eig_rotation)) {
    return "mapping.degeneracy_min_eig: must be >= 0";
  }
  if (degeneracy_confirm_scans < 1 || degeneracy_confirm_scans > 100) {
    return "mapping.degeneracy_confirm_scans: must be in [1, 100]";
  }
  if (max_imu_buffer < 16) return "mapping.max_imu_buffer: must be >= 16";
  return {};
}

}  // namespace frlio::core
