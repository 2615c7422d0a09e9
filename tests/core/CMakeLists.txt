# Tests of frlio_core; input/ holds the tests of frlio_core_input. Keep the add_subdirectory line.
add_subdirectory(input)
include(${CMAKE_CURRENT_LIST_DIR}/core_tests.cmake)
