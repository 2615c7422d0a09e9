# frlio_core_input: scan accumulator and preprocessing (placeholder until its sources land)
add_library(frlio_core_input INTERFACE)
target_include_directories(frlio_core_input INTERFACE ${PROJECT_SOURCE_DIR}/src)
