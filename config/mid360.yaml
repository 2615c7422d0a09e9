# fr-lio default: Livox Mid-360 (built-in 200 Hz IMU, acceleration in g) on an indoor drone in a
# 6 x 6 x 12 m motion-capture arena, real time on 2 CPU cores. FAST-LIO keys plus ours
# (init, initial_cov, accumulator, sync, flight). `frlio replay --print-config` shows every key.
common:
  lid_topic: "/livox/lidar"        # 100 Hz CustomMsg packets (the accumulator builds 10 Hz scans)
  imu_topic: "/livox/imu"
  time_sync_en: false              # the Mid-360 stamps LiDAR and IMU on one clock
  time_offset_lidar_to_imu: 0.0    # s

preprocess:
  lidar_type: 1                    # 1 Livox CustomMsg, 2 Velodyne, 3 Ouster, 4 generic PointCloud2
  scan_line: 4                     # Mid-360 has 4 laser lines
  blind: 0.4                       # m: drops the airframe, props and landing gear
  timestamp_unit: 3                # ns (only used for PointCloud2 input)
  scan_rate: 10                    # Hz
  point_filter_num: 2              # ~200 k pts/s -> ~10 k points per scan before the voxel filter
  voxel_size: 0.0                  # 0: the estimator downsamples after deskew (filter_size_surf)

mapping:
  # Accelerometer variance per sample, (m/s^2)^2 (FAST-LIO's convention; FAST-LIO: 0.1). The
  # Mid-360's BMI088-class accelerometer has 175 ug/sqrt(Hz) of white noise: 6e-4 per 200 Hz
  # sample. 0.01 leaves a 17x margin for what a white-noise model leaves out (vibration aliases,
  # scale errors). With 0.1 the filter explains a 0.1 m/s^2 error for seconds as noise, so it
  # cannot use the IMU to hold the arena's weak z: RPE(1 s) over 78 arena flights 1.32 -> 1.08 cm
  # (docs/RESULTS.md, session 8).
  acc_cov: 0.01
  gyr_cov: 0.1
  b_acc_cov: 0.0001
  b_gyr_cov: 0.0001
  fov_degree: 360.0
  det_range: 40.0                  # m (Mid-360 range at 10 % reflectivity)
  extrinsic_est_en: false          # known mount; online estimation is weakly observable indoors
  extrinsic_T: [-0.011, -0.02329, 0.04412]   # m, LiDAR origin in the IMU frame (Livox datasheet)
  extrinsic_R: [1.0, 0.0, 0.0,
                0.0, 1.0, 0.0,
                0.0, 0.0, 1.0]
  filter_size_surf: 0.2            # m: ~1.5-3 k points per scan in a 6 x 6 x 12 m room
  filter_size_map: 0.2             # m
  max_iteration: 3                 # 4 passes at most
  cube_side_length: 200.0          # m, > 3 x det_range
  # Plane fits take 8 neighbours (FAST-LIO: 5). With 0.2 m map voxels and 2 cm range noise a
  # 5-point fit tilts its normal by tens of degrees often enough to put ~240 units of false
  # information on the arena's weakly observed vertical axis (ideal sensors: ~22); the estimate
  # then wanders in z. 8 points cut that to ~44 and halve the arena's error (docs/RESULTS.md).
  num_neighbors: 8
  # Each point weighs by its residual's variance: its own noise plus the fitted plane's error at
  # it (few, narrow or far neighbours: more). Poor fits on posts and small faces count less.
  plane_uncertainty: true
  # ... and the neighbours' own scatter about their fitted plane: an edge, post or small box fitted
  # as a plane is a model error of that size. 50 arena flights: RPE(1 s) 1.11 -> 0.92 cm.
  plane_fit_variance: true
  # Point budget per scan: over it, points where the remembered surfaces face the weakest
  # direction (or nothing is known yet) stay and the surplus is thinned evenly. ~3 000 points per
  # arena scan -> 1 200: ~2.5x less k-NN, accuracy unchanged (docs/RESULTS.md); bounds a large hall.
  max_registration_points: 1200
  surface_memory_cell: 0.3         # m, cell of the remembered surface normals
  point_budget_warmup: 1.0         # s after the map is built (every point until then); the
                                   # budget is also off while extrinsic_est_en is true
  # Map insertion skips a point within filter_size_map/4 of its fitted plane whose projection
  # onto the plane lies in a voxel that already holds the surface: 2 cm range noise otherwise keeps
  # filling the voxels beside each wall (the map grows and its surfaces thicken; FAST-LIO does so).
  skip_represented_surface: true
  # A map voxel keeps its first point (FAST-LIO replaces it by any later point nearer the voxel
  # centre, which writes the pose error of the moment into the map): 76 arena flights meet both
  # #5 targets with it (73 without), docs/RESULTS.md session 11.
  map_keep_first_point: true
  # Degeneracy flag (status degraded): the surfaces facing the least constrained direction
  # (within 60°) give less than this sum of (n·axis)², about that many points squarely facing it.
  # Measured: corridor axis max 1.7, closed arena min 2.2 (the arena's z is weak: Mid-360 FoV).
  degeneracy_min_facing_information: 2.0
  degeneracy_min_eig_position: 0.0 # off: the raw eigenvalue also counts the normals' fit noise
  # The status changes only after this many scans in a row agree: a lone weak scan is the
  # non-repetitive pattern sampling few facing points (2 of 188 arena hover scans), not a corridor.
  degeneracy_confirm_scans: 2

init:
  duration_s: 1.0                  # stand still this long after power-up
  min_samples: 100
  max_gyro_std_rad_s: 0.05         # motion during init is refused and reported
  max_acc_std_ratio: 0.05
  motion_block_s: 0.1              # spread of 0.1 s means: rotor vibration averages out
  gravity_align: true              # z up, as PX4 expects
  acc_unit: auto                   # auto | g | m/s2 (Livox sends g)
  # Standstill hold: until the IMU first shows motion, fuse zero velocity at every scan, so the
  # weakly observed z does not wander while the drone waits to take off (arena: 2-4 cm, which the
  # onset-aligned ATE then carries through the flight). One-way: it never returns in flight.
  standstill_hold: true
  standstill_velocity_sigma_m_s: 0.01
  standstill_max_gyro_change_rad_s: 0.01   # vs init's mean: a multirotor turns to accelerate
  standstill_max_acc_change_m_s2: 0.3      # vs init's mean: thrust change (take-off)
  standstill_max_displacement_m: 0.05      # the LiDAR saw motion the IMU test missed

initial_cov:
  # What the filter knows when init ends (FAST-LIO: 1 for both). The world frame is defined at the
  # init pose, so its position is known exactly (1 mm), and the motion check passed, so the
  # vehicle is at rest (1 cm/s). With 1 m and 1 m/s the first scans could move the pose freely
  # along the arena's weakly observed z, and the map was built on that offset: mean RPE(1 s) of 50
  # arena flights outside the accuracy table 1.55 -> 1.39 cm (docs/RESULTS.md, session 7).
  pos_var: 1.0e-6                  # m^2
  vel_var: 1.0e-4                  # (m/s)^2
accumulator:
  mode: auto                       # packets shorter than half a window are grouped by time
  window_ms: 100.0                 # scan length, aligned to the first packet
  max_gap_ms: 5.0                  # a lost 10 ms packet is a gap

sync:
  imu_gap_ms: 50.0                 # reported IMU gap
  max_pending_scans: 20

publish:
  mode: imu_rate                   # imu_rate (flight) | scan_rate (FAST-LIO baseline)
  path_rate_hz: 10.0

flight:
  propagation: integrated          # integrated | single_step (fr-lio reference)
  chain_after_s: 0.5
  alpha: 0.05                      # the paper's EMA (f_c = 1.6 Hz at 200 Hz) on what the IMU does not explain
  velocity_filter: predictive      # predictive: EMA on the IMU-unexplained part (no lag) | paper
  pose_filter: predictive          # predictive: SLERP/EMA after a gyro-driven prediction | paper
  position_filter: raw             # raw (as the paper): corrections arrive as 10 Hz steps of a
                                   # few mm | predictive: smoothed, +0.2 cm RPE(1 s) (docs/flight.md)
  snap_after_gap_s: 0.5            # the first correction after a longer gap is published at once
  level_output: true               # outputs in the frame the estimated gravity levels (z up);
                                   # the map keeps init's tilt (accelerometer bias / g)
  imu_only_horizon_s: 2.0          # IMU-only output older than this is flagged invalid (PX4
                                   # gets NaN); covers a 1.5 s dropout, drift <= 0.04 m in
                                   # simulation (docs/RESULTS.md)

pcd_save:
  pcd_save_en: true
  interval: -1
