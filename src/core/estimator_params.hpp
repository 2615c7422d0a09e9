// Parameters of the estimator core (FAST-LIO2 keys in comments); the YAML loader fills them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace frlio::core {

/// How raw accelerometer values are scaled to m/s² (decided once at init, shared by every user).
enum class AccelerationUnit { kAuto, kG, kMetersPerSecond2 };

/// Which point represents a voxel of the deskewed scan (mapping.filter_size_surf).
enum class VoxelRepresentative {
  kCentroid,         ///< PCL VoxelGrid / FAST-LIO: the mean (off-surface at edges and corners)
  kNearestToCentre,  ///< the real point nearest the voxel centre (always on a surface)
};

/// IMU noise, per-sample variances as FAST-LIO defines them (mapping.acc_cov, ...).
struct ImuNoiseParams {
  double acc_cov = 0.1;     ///< mapping.acc_cov
  double gyr_cov = 0.1;     ///< mapping.gyr_cov
  double b_acc_cov = 1e-4;  ///< mapping.b_acc_cov
  double b_gyr_cov = 1e-4;  ///< mapping.b_gyr_cov
  /// false (FAST-LIO): the covs are per-sample variances and Δt sits inside F_w, so the added
  /// covariance per step is cov·Δt² (IMU-rate dependent). true: the covs are continuous white-
  /// noise densities (units²/Hz) and the step adds cov·Δt (rate independent). See
  /// docs/estimator.md.
  bool continuous_time = false;
};

/// LiDAR pose in the IMU frame: p_i = R_i_l p_l + t_i_l (Mid-360 defaults).
struct ExtrinsicParams {
  Eigen::Vector3d t_i_l_m{-0.011, -0.02329, 0.04412};   ///< mapping.extrinsic_T
  Eigen::Matrix3d R_i_l = Eigen::Matrix3d::Identity();  ///< mapping.extrinsic_R (row-major in YAML)
  bool estimate_online = false;                         ///< mapping.extrinsic_est_en
};

/// The hold between init and the first motion (init.standstill_*, ours; core/standstill.hpp).
struct StandstillParams {
  bool enabled = false;                 ///< false: no hold (FAST-LIO)
  double velocity_sigma_m_s = 0.01;     ///< σ of the zero-velocity measurement, per scan
  double max_gyro_change_rad_s = 0.01;  ///< |interval mean gyro − init's| above: moving
  double max_acc_change_m_s2 = 0.3;     ///< |interval mean specific force − init's| above: moving
  double max_displacement_m = 0.05;     ///< |p − init's p| above: moving
};

/// Static initialisation (ours: FAST-LIO has no motion check and no levelling).
struct InitParams {
  double duration_s = 1.0;           ///< static window collected before init
  int min_samples = 100;             ///< at least this many IMU samples
  double max_gyro_std_rad_s = 0.05;  ///< above: "moving during init", refused and reported
  double max_acc_std_ratio = 0.05;   ///< acc std (vector, ≥ norm std) / mean norm above: moving
  double max_gyro_bias_rad_s = 0.1;  ///< |mean gyro| above: rotating, not a bias
  /// The motion check compares means over blocks of this length, not single samples: rotor
  /// vibration (100-300 Hz, aliased by 200 Hz sampling) averages out, real motion does not.
  double motion_block_s = 0.1;
  bool gravity_align = true;  ///< level the world frame (z up), as PX4 expects
  AccelerationUnit acc_unit = AccelerationUnit::kAuto;
  double gravity_m_s2 = 9.80665;  ///< magnitude the S2 gravity is held at
  /// FAST-LIO's 9.81/|ā| rescale (absorbs acc scale error); false: pure unit factor (1 or g).
  bool rescale_acc_to_gravity = true;
  StandstillParams standstill;
};

/// Initial error-state standard deviations (FAST-LIO's init_P, as variances in its code).
struct InitialCovarianceParams {
  double pos_var = 1.0;
  double rot_var = 1.0;
  double R_i_l_var = 1e-5;
  double t_i_l_var = 1e-5;
  double vel_var = 1.0;
  double b_g_var = 1e-4;
  double b_a_var = 1e-3;
  double grav_var = 1e-5;
};

/// The iterated update, registration and map (mapping.* and FAST-LIO internals made explicit).
struct EstimatorParams {
  ImuNoiseParams imu_noise;
  ExtrinsicParams extrinsic;
  InitParams init;
  int max_iteration = 3;  ///< mapping.max_iteration (passes = max_iteration + 1)
  VoxelRepresentative scan_voxel = VoxelRepresentative::kNearestToCentre;
  double filter_size_surf_m = 0.5;    ///< mapping.filter_size_surf (scan voxel)
  double filter_size_map_m = 0.5;     ///< mapping.filter_size_map (map voxel)
  double det_range_m = 40.0;          ///< mapping.det_range
  double cube_side_length_m = 200.0;  ///< mapping.cube_side_length (must be > 3 det_range; the
                                      ///< cube moves within 1.5 det_range of a face)
  double laser_point_cov = 0.001;     ///< measurement variance, m²
  int num_neighbors = 5;              ///< plane fit neighbours
  /// Point budget per scan (0: every downsampled point, as FAST-LIO). Over it, the points where
  /// the remembered surfaces face the weakest direction or nothing is known stay, the surplus is
  /// thinned evenly (core/point_budget.hpp). Bounds the per-scan cost in large scenes.
  int max_registration_points = 0;
  /// The budget starts this long after the map is built: until then every point registers and
  /// enters the map, while the young map fills in and the filter converges from its prior.
  double point_budget_warmup_s = 1.0;
  double surface_memory_cell_m = 0.3;  ///< cell of the remembered surface normals
  /// Map insertion skips points that only repeat a mapped surface
  /// (map::InsertionCase::kSkipSurface). false: FAST-LIO, whose map keeps growing with noise.
  bool skip_represented_surface = false;
  /// A map voxel keeps the first point inserted into it (map::IkdTreeParams::
  /// downsample_keeps_existing). false: FAST-LIO, whose on-tree downsampling replaces it by any
  /// later point nearer the voxel centre, so the map keeps taking on the pose error of the moment
  /// along a weakly observed axis (docs/estimator.md, "Map voxels keep their first point").
  bool map_keep_first_point = false;
  double max_neighbor_sq_dist_m2 = 5.0;  ///< 5th neighbour farther: no plane
  double plane_threshold_m = 0.1;        ///< neighbour off the plane: no plane
  /// Weigh each point by its residual's variance: laser_point_cov × (1 + the fitted plane's own
  /// offset variance at the point, plane_offset_variance_ratio). false: every point weighs the
  /// same (FAST-LIO). Poorly determined fits (few, narrow or far neighbours) then count less.
  bool plane_uncertainty = false;
  /// Add the neighbours' scatter about the fitted plane (Plane::fit_variance_m2) to each
  /// residual's variance. false: FAST-LIO. Neighbourhoods that are no plane (edges, posts, small
  /// boxes) then count as the model error they carry; docs/estimator.md §Plane uncertainty.
  bool plane_fit_variance = false;
  double convergence_eps = 0.001;           ///< per-component increment bound
  double time_offset_lidar_to_imu_s = 0.0;  ///< common.time_offset_lidar_to_imu
  InitialCovarianceParams initial_cov;
  /// Point accepted if |r| < residual_gate_factor·sqrt(range): FAST-LIO's 1 − 0.9|r|/√range > 0.9
  /// is factor 1/9.
  double residual_gate_factor = 1.0 / 9.0;
  double init_insert_time_s = 0.1;  ///< first scans: insertion skips the voxel test
  double max_imu_gap_s = 0.05;      ///< IMU may end at most this before scan end (extrapolated)
  /// Degenerate if the surfaces facing the least constrained position direction (within 60°)
  /// give less than this Σ (n·axis)² — about that many points squarely facing it. The raw
  /// eigenvalue below also counts the fitted normals' scatter, which every direction collects.
  double degeneracy_min_facing_information = 2.0;
  /// Degenerate if min eigenvalue of HᵀH position block (Σ n nᵀ over effective points) is below
  /// (0: off; normal-fit noise alone puts it at 3-10 for an unconstrained direction).
  double degeneracy_min_eig_position = 0.0;
  /// Degenerate if min eigenvalue of HᵀH rotation block (m²) is below.
  double degeneracy_min_eig_rotation = 10.0;
  /// Scans in a row the test must agree before the degraded status sets or clears
  /// (core/degeneracy_flag.hpp); 1: each scan's own test.
  int degeneracy_confirm_scans = 1;
  std::size_t max_imu_buffer = 4000;  ///< IMU samples buffered without scans (then oldest dropped)

  /// Empty when valid, else "key: reason" naming the first bad key (FAST-LIO key names).
  [[nodiscard]] std::string validate() const;
};

}  // namespace frlio::core
