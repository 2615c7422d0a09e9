# frlio_eval: owned by the eval module (placeholder until it lands)
add_library(frlio_eval INTERFACE)
target_include_directories(frlio_eval INTERFACE ${PROJECT_SOURCE_DIR}/src)
