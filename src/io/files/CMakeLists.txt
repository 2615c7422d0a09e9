# frlio_io_files: TUM trajectories, PCD clouds, numeric CSV tables (plain files, no ROS).
frlio_add_library(frlio_io_files
  SOURCES text_number.cpp tum.cpp pcd.cpp csv.cpp
  PUBLIC_DEPS Eigen3::Eigen)
