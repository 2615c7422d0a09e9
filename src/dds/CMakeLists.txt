# frlio_dds: owned by the dds module (placeholder until it lands)
add_library(frlio_dds INTERFACE)
target_include_directories(frlio_dds INTERFACE ${PROJECT_SOURCE_DIR}/src)
