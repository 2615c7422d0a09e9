# Tests of frlio_eval: every metric against hand-computed answers.
frlio_add_gtest(frlio_eval_tests
  SOURCES
    statistics_test.cpp
    association_test.cpp
    alignment_test.cpp
    savitzky_golay_test.cpp
    trajectory_metrics_test.cpp
    velocity_metrics_test.cpp
    interval_stats_test.cpp
    dropout_test.cpp
    evaluate_test.cpp
    inputs_test.cpp
  LIBS frlio_eval frlio_io_files)
