# Tests of frlio_io_bag: metadata.yaml, sqlite3 storage, bag directories/split bags, ROS 1 bags.
find_package(SQLite3 REQUIRED)
frlio_add_gtest(frlio_io_bag_tests
  SOURCES
    metadata_test.cpp
    sqlite3_test.cpp
    directory_test.cpp
    ros1_test.cpp
    ros1_scan_test.cpp
    convert_test.cpp
  LIBS frlio_io_bag frlio_io_mcap frlio_io_codec SQLite::SQLite3 frlio_librosbag)

# Cutting every real ROS 1 bag at every record (minutes): not in the default run.
frlio_add_gtest(frlio_io_ros1_sweep_tests
  SOURCES ros1_truncation_sweep_test.cpp
  LIBS frlio_io_bag
  LABELS slow
  TIMEOUT 3600)
