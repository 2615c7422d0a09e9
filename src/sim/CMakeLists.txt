# frlio_sim_models: scenes, trajectories, Mid-360 and IMU models, mocap, faults and the in-memory
# flight API (Eigen + core sensor types only; link this from unit tests of other modules).
frlio_add_library(frlio_sim_models
  SOURCES random.cpp scene.cpp scenes.cpp trajectory.cpp trajectories.cpp mid360.cpp
          imu_model.cpp faults.cpp flight.cpp
  PUBLIC_DEPS Eigen3::Eigen frlio_core)

# frlio_sim: the models plus bag/ground-truth output (rosbag2 through frlio_io).
frlio_add_library(frlio_sim
  SOURCES flight_output.cpp
  PUBLIC_DEPS frlio_sim_models frlio_io_codec frlio_io_bag frlio_io_files)
