# Micro-benchmarks of frlio_core_input: scan assembly, preprocessing, voxel downsample.
frlio_add_benchmark(bench_core_input SOURCES core_input_bench.cpp LIBS frlio_core_input)
