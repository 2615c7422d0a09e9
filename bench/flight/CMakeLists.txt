# Flight-layer benchmarks (Google Benchmark): the IMU thread's per-sample work.
frlio_add_benchmark(frlio_flight_bench
  SOURCES flight_bench.cpp
  LIBS frlio_flight)
