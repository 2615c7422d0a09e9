# frlio_io_mcap (placeholder until its sources land)
add_library(frlio_io_mcap INTERFACE)
target_include_directories(frlio_io_mcap INTERFACE ${PROJECT_SOURCE_DIR}/src)
