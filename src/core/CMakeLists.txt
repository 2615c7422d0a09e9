# frlio_core: owned by the core module (placeholder until it lands)
add_library(frlio_core INTERFACE)
target_include_directories(frlio_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
