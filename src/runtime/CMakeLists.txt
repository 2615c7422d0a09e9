# frlio_runtime: owned by the runtime module (placeholder until it lands)
add_library(frlio_runtime INTERFACE)
target_include_directories(frlio_runtime INTERFACE ${PROJECT_SOURCE_DIR}/src)
