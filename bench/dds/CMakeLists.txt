# dds_latency: publish -> receive latency over loopback between two processes (plain CLI).
add_executable(dds_latency dds_latency.cpp)
target_link_libraries(dds_latency PRIVATE frlio_dds frlio_io_codec)
frlio_set_warnings(dds_latency)
