# Codec throughput: CDR/ROS 1 encode+decode and conversions on Mid-360-sized messages.
frlio_add_benchmark(frlio_bench_io_codec SOURCES bench_codec.cpp LIBS frlio_io_codec)
