# Tests of frlio_pipeline: sync rules on crafted streams, end-to-end on a simulated flight.
frlio_add_gtest(frlio_pipeline_tests
  SOURCES lio_pipeline_sync_test.cpp replay_test.cpp real_imu_test.cpp
  LIBS frlio_pipeline frlio_sim)
# Accuracy-side checks on simulated flights: degeneracy flag, online extrinsic estimation.
frlio_add_gtest(frlio_pipeline_accuracy_tests
  SOURCES degeneracy_test.cpp extrinsic_estimation_test.cpp
  LIBS frlio_pipeline frlio_sim frlio_io_config)
# 10-minute resident-memory soak (slow: `ctest -L slow -R RssSoak`).
frlio_add_gtest(frlio_pipeline_soak_tests
  SOURCES rss_soak_test.cpp
  LIBS frlio_pipeline frlio_sim frlio_io_config
  LABELS slow
  TIMEOUT 1800)
