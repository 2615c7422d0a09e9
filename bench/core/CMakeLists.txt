# Estimator benchmarks (Google Benchmark): IMU propagation and per-scan processing in a room.
frlio_add_benchmark(frlio_core_bench
  SOURCES core_bench.cpp ${PROJECT_SOURCE_DIR}/tests/core/synthetic.cpp
  LIBS frlio_core frlio_map)
target_include_directories(frlio_core_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
