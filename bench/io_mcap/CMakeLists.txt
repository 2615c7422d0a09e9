# MCAP read/write throughput (Google Benchmark) on Mid-360-shaped synthetic data.
frlio_add_benchmark(frlio_bench_io_mcap SOURCES mcap_bench.cpp LIBS frlio_io_mcap frlio_io_codec)
