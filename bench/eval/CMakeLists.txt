# Benchmarks of frlio_eval: a 60 s, 200 Hz flight evaluated end to end (no plotting).
frlio_add_benchmark(frlio_eval_bench SOURCES eval_bench.cpp LIBS frlio_eval)
