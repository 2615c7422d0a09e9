# Cross-vendor interop: eProsima Fast DDS (Debian's libfastrtps-dev) against frlio::dds on Cyclone,
# on loopback, a domain of its own per test (tests/dds/test_domain.hpp). Runs `frlio` as a child
# process for the CLI cases.
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
option(FRLIO_FASTDDS_TESTS "Build the Fast DDS <-> Cyclone cross-vendor tests" ${fastrtps_FOUND})
if(NOT FRLIO_FASTDDS_TESTS)
  return()
endif()
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND)
  message(STATUS "fr-lio: Fast DDS (libfastrtps-dev) not found: cross-vendor tests skipped")
  return()
endif()

frlio_add_gtest(frlio_fastdds_tests
  SOURCES cross_vendor_test.cpp fastdds_loopback.cpp
  LIBS frlio_dds frlio_io_codec frlio_io_bag fastrtps fastcdr
  TIMEOUT 120)
target_compile_definitions(frlio_fastdds_tests PRIVATE FRLIO_BINARY="$<TARGET_FILE:frlio>")
add_dependencies(frlio_fastdds_tests frlio)

# Cross-vendor latency on loopback, run by hand (numbers in docs/RESULTS.md), not by ctest.
add_executable(frlio_fastdds_latency cross_vendor_latency.cpp fastdds_loopback.cpp)
target_link_libraries(frlio_fastdds_latency PRIVATE frlio_dds frlio_io_codec fastrtps fastcdr)
frlio_set_warnings(frlio_fastdds_latency)
