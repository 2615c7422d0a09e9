# Tests of frlio_pipeline: sync rules on crafted streams, end-to-end on a simulated flight.
frlio_add_gtest(frlio_pipeline_tests
  SOURCES lio_pipeline_sync_test.cpp replay_test.cpp
  LIBS frlio_pipeline frlio_sim)
