# Tests of frlio_core_input.
frlio_add_gtest(frlio_core_input_tests
  SOURCES scan_accumulator_test.cpp preprocessor_test.cpp voxel_downsample_test.cpp
  LIBS frlio_core_input)
