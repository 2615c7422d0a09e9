# Estimator benchmarks (Google Benchmark): IMU propagation and per-scan processing in a room.
frlio_add_benchmark(frlio_core_bench
  SOURCES core_bench.cpp ${PROJECT_SOURCE_DIR}/tests/core/synthetic.cpp
  LIBS frlio_core frlio_map)
target_include_directories(frlio_core_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)

# frlio_bench_scan: per-scan time distribution, stage breakdown, replay speed, RSS and ATE of the
# deterministic pipeline on the in-memory simulated flight or a bag (a CLI, not Google Benchmark).
add_executable(frlio_bench_scan scan_bench.cpp)
target_link_libraries(frlio_bench_scan PRIVATE frlio_pipeline frlio_sim_models frlio_eval
                                               frlio_io_config frlio_io_files)
frlio_set_warnings(frlio_bench_scan)
