# Tests of the Python helpers in scripts/ (standard library only).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME scripts_check_targets
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_targets_test.py)
set_tests_properties(scripts_check_targets PROPERTIES LABELS "unit" TIMEOUT 60)
