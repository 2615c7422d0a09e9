# frlio_io: owned by the io module (placeholder until it lands)
add_library(frlio_io INTERFACE)
target_include_directories(frlio_io INTERFACE ${PROJECT_SOURCE_DIR}/src)
