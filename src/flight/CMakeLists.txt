# frlio_flight: owned by the flight module (placeholder until it lands)
add_library(frlio_flight INTERFACE)
target_include_directories(frlio_flight INTERFACE ${PROJECT_SOURCE_DIR}/src)
