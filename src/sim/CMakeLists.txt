# frlio_sim: owned by the sim module (placeholder until it lands)
add_library(frlio_sim INTERFACE)
target_include_directories(frlio_sim INTERFACE ${PROJECT_SOURCE_DIR}/src)
