# Velodyne VLP-16 (PointCloud2 with per-point `time` in seconds relative to the header stamp, as the
# ROS velodyne driver writes it) with an external m/s^2 IMU. FAST-LIO velodyne.yaml values.
common:
  lid_topic: "/velodyne_points"
  imu_topic: "/imu/data"
  time_sync_en: false
  time_offset_lidar_to_imu: 0.0

preprocess:
  lidar_type: 2
  scan_line: 16
  blind: 2.0
  timestamp_unit: 0                # s (nebula/velodyne_driver `time`: float32 s)
  scan_rate: 10
  point_filter_num: 4

mapping:
  acc_cov: 0.1
  gyr_cov: 0.1
  b_acc_cov: 0.0001
  b_gyr_cov: 0.0001
  fov_degree: 180.0
  det_range: 100.0
  extrinsic_est_en: false
  extrinsic_T: [0.0, 0.0, 0.28]
  extrinsic_R: [1.0, 0.0, 0.0,
                0.0, 1.0, 0.0,
                0.0, 0.0, 1.0]
  filter_size_surf: 0.5
  filter_size_map: 0.5
  max_iteration: 3
  cube_side_length: 1000.0

init:
  acc_unit: m/s2

accumulator:
  mode: passthrough                # one PointCloud2 = one scan

publish:
  mode: scan_rate
