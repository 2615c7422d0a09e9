# Tests of frlio_dds. Every test configures Cyclone for loopback itself, on a domain of its own
# (test_domain.hpp).
find_package(CycloneDDS REQUIRED)
frlio_add_gtest(frlio_dds_tests
  SOURCES ros2_names_test.cpp px4_conversion_test.cpp sample_checks_test.cpp echo_format_test.cpp
    pubsub_test.cpp qos_mismatch_test.cpp play_test.cpp
  LIBS frlio_dds frlio_io_codec frlio_io_bag CycloneDDS::ddsc
  TIMEOUT 60)
# The idlc header (descriptors live in frlio_dds) for the raw-API XCDR2 writer.
target_include_directories(frlio_dds_tests PRIVATE
  $<TARGET_PROPERTY:frlio_dds_idl,INTERFACE_INCLUDE_DIRECTORIES>)

# `frlio play` → `frlio topic list|hz` on loopback: names, types, counts, timing, --topics.
if(TARGET frlio)
  add_test(NAME cli_play
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/play_test.sh $<TARGET_FILE:frlio>
                   ${PROJECT_BINARY_DIR}/cli_play)
  set_tests_properties(cli_play PROPERTIES LABELS "e2e" TIMEOUT 120)
endif()
