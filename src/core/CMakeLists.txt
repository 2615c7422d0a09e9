# frlio_core: the estimator (owned by the estimator engineer) and, in input/, scan assembly and
# preprocessing (frlio_core_input). Keep the add_subdirectory line below.
add_subdirectory(input)

add_library(frlio_core INTERFACE)
target_include_directories(frlio_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frlio_core INTERFACE Eigen3::Eigen)
