# Tests of frlio_runtime: building blocks, the bag player, and threaded == deterministic on a
# simulated flight.
frlio_add_gtest(frlio_runtime_tests
  SOURCES building_blocks_test.cpp runtime_equivalence_test.cpp bag_player_test.cpp
  LIBS frlio_runtime frlio_sim
  TIMEOUT 600)
