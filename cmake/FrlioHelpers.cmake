# Helpers shared by every module: warnings per target, tests and benchmarks.

function(frlio_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  # A unity batch #includes each .cpp, so GCC takes a pimpl holding types of that file's
  # anonymous namespace for a header class that could break the ODR; every such class here is
  # defined in its own .cpp only.
  if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
endfunction()

# frlio_add_library(NAME SOURCES ... [DEPS ...] [PUBLIC_DEPS ...])
function(frlio_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  frlio_set_warnings(${name})
endfunction()

# frlio_add_gtest(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
# One executable per module; every TEST() becomes its own ctest entry.
function(frlio_add_gtest name)
  if(NOT FRLIO_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    FRLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FRLIO_SHARED_DATA_DIR="${FRLIO_SHARED_DATA_DIR}")
  frlio_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# frlio_add_benchmark(NAME SOURCES ... LIBS ...)
function(frlio_add_benchmark name)
  if(NOT FRLIO_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  frlio_set_warnings(${name})
endfunction()

# frlio_add_fuzzer(NAME SOURCES ... LIBS ...): libFuzzer target, built with -DFRLIO_FUZZ=ON (clang).
function(frlio_add_fuzzer name)
  if(NOT FRLIO_FUZZ)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(fuzz_targets ${name})
endfunction()
