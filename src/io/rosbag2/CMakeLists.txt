# frlio_io_bag (placeholder until its sources land)
add_library(frlio_io_bag INTERFACE)
target_include_directories(frlio_io_bag INTERFACE ${PROJECT_SOURCE_DIR}/src)
