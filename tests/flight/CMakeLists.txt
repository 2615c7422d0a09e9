# Tests of frlio_flight: analytic IMU cases, guard, chaining, filter, health.
frlio_add_gtest(frlio_flight_tests
  SOURCES forward_propagator_test.cpp level_frame_test.cpp output_filter_test.cpp
  LIBS frlio_flight frlio_core)
