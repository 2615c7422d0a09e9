# Tests of frlio_map: the tree against a brute-force oracle, the cube manager, insertion policy.
frlio_add_gtest(frlio_map_tests
  SOURCES ikd_tree_test.cpp ikd_tree_adversarial_test.cpp ikd_tree_bucket_test.cpp local_map_test.cpp
          map_insertion_test.cpp
  LIBS frlio_map)
# Long randomized soak (~2 min idle, ~7 min on a loaded 2-core VM): ctest -L slow -R IkdTreeSoak.
frlio_add_gtest(frlio_map_soak_tests
  SOURCES ikd_tree_soak_test.cpp
  LIBS frlio_map
  LABELS slow TIMEOUT 1200)
