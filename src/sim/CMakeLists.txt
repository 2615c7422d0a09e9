# frlio_sim: scenes, trajectories, Mid-360 and IMU models, mocap, faults, flights (Eigen + core types).
frlio_add_library(frlio_sim
  SOURCES random.cpp scene.cpp scenes.cpp trajectory.cpp trajectories.cpp mid360.cpp
          imu_model.cpp faults.cpp flight.cpp
  PUBLIC_DEPS Eigen3::Eigen frlio_core)
