# Tests of frlio_io_codec.
frlio_add_gtest(frlio_io_codec_tests
  SOURCES
    test_cdr.cpp
    test_custom_points_bulk.cpp
    test_ros1.cpp
    test_message_definitions.cpp
    test_point_cloud2_access.cpp
    test_sensor_conversions.cpp
    test_ros1_real_data.cpp
  LIBS frlio_io_codec)
add_subdirectory(cyclone_oracle)
