# frlio_flight: IMU-rate forward propagation, output filtering and health (needs frlio_core only).
frlio_add_library(frlio_flight
  SOURCES forward_propagator.cpp level_frame.cpp output_filter.cpp
  PUBLIC_DEPS frlio_core Eigen3::Eigen)
