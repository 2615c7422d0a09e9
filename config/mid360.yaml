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
  acc_cov: 0.1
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
  # Degeneracy flag (status degraded): smallest eigenvalue of sum(n n^T) over the effective points
  # (position block of H^T H). Plane normals fitted to 2 cm-noise Mid-360 points scatter by a few
  # degrees, so even a direction no surface constrains collects ~N sigma_n^2 = 10-40 at the
  # ~1600 effective points of a 0.2 m-voxel scan (measured in the simulated corridor: p90 23-33,
  # max 41); a real constraint in the closed 6 x 6 m arena gives >= 43 (median 110-300). The
  # built-in default 10 is below that noise floor and never fires.
  degeneracy_min_eig_position: 40.0

init:
  duration_s: 1.0                  # stand still this long after power-up
  min_samples: 100
  max_gyro_std_rad_s: 0.05         # motion during init is refused and reported
  max_acc_std_ratio: 0.05
  motion_block_s: 0.1              # spread of 0.1 s means: rotor vibration averages out
  gravity_align: true              # z up, as PX4 expects
  acc_unit: auto                   # auto | g | m/s2 (Livox sends g)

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
  snap_after_gap_s: 0.5            # the first correction after a longer gap is published at once
  imu_only_horizon_s: 1.0          # IMU-only output older than this is flagged invalid

pcd_save:
  pcd_save_en: true
  interval: -1
