# frlio_io_files (placeholder until its sources land)
add_library(frlio_io_files INTERFACE)
target_include_directories(frlio_io_files INTERFACE ${PROJECT_SOURCE_DIR}/src)
