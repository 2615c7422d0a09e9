# frlio_bench_io_bag: write/read throughput of db3, MCAP and MCAP+zstd bags via open_bag/create_bag.
add_executable(frlio_bench_io_bag bench_io_bag.cpp)
target_link_libraries(frlio_bench_io_bag PRIVATE frlio_io_bag frlio_io_codec)
frlio_set_warnings(frlio_bench_io_bag)
