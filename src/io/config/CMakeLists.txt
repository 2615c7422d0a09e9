# frlio_io_config (placeholder until its sources land)
add_library(frlio_io_config INTERFACE)
target_include_directories(frlio_io_config INTERFACE ${PROJECT_SOURCE_DIR}/src)
