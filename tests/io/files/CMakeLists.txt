# Tests of frlio_io_files (TUM, PCD, CSV).
frlio_add_gtest(frlio_io_files_tests
  SOURCES tum_test.cpp pcd_test.cpp csv_test.cpp
  LIBS frlio_io_files)
