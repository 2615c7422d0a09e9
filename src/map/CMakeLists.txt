# frlio_map: owned by the map module (placeholder until it lands)
add_library(frlio_map INTERFACE)
target_include_directories(frlio_map INTERFACE ${PROJECT_SOURCE_DIR}/src)
