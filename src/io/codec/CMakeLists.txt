# frlio_io_codec (placeholder until its sources land)
add_library(frlio_io_codec INTERFACE)
target_include_directories(frlio_io_codec INTERFACE ${PROJECT_SOURCE_DIR}/src)
