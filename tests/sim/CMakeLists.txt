# Tests of frlio_sim: scenes, trajectories, IMU, LiDAR, mocap, faults, determinism.
frlio_add_gtest(frlio_sim_tests
  SOURCES scene_test.cpp trajectory_test.cpp imu_test.cpp lidar_test.cpp flight_test.cpp
  LIBS frlio_sim_models)

# Bag and ground-truth output (needs frlio_io).
frlio_add_gtest(frlio_sim_output_tests
  SOURCES output_test.cpp
  LIBS frlio_sim)
