# Tests of frlio_node. Every test configures Cyclone for loopback itself, on a domain of its own.
frlio_add_gtest(frlio_node_tests
  SOURCES node_units_test.cpp live_node_test.cpp
  LIBS frlio_node frlio_sim
  TIMEOUT 90)

# The real binaries: `frlio play` + `frlio run --duration` + `frlio topic hz /odom` on loopback.
if(FRLIO_BUILD_TESTS)
  add_test(NAME node_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node_end_to_end.sh $<TARGET_FILE:frlio>
                   ${PROJECT_BINARY_DIR}/node_end_to_end)
  set_tests_properties(node_end_to_end PROPERTIES LABELS "e2e" TIMEOUT 120)
endif()
