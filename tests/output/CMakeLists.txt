# Tests of frlio_output: ROS message conversion and the recorded bag read back.
frlio_add_gtest(frlio_output_tests
  SOURCES levels_outputs_test.cpp recording_sink_test.cpp
  LIBS frlio_output frlio_io_bag frlio_io_codec frlio_io_files frlio_flight frlio_pipeline)
