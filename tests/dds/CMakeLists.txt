# Tests of frlio_dds. Every test configures Cyclone for loopback itself and uses a random domain id.
frlio_add_gtest(frlio_dds_tests
  SOURCES ros2_names_test.cpp px4_conversion_test.cpp sample_checks_test.cpp echo_format_test.cpp
    pubsub_test.cpp
  LIBS frlio_dds frlio_io_codec
  TIMEOUT 60)
