# Tests of frlio_map: the tree against a brute-force oracle, the cube manager, insertion policy.
set(FRLIO_IKD_TREE_TESTS ikd_tree_test.cpp ikd_tree_adversarial_test.cpp ikd_tree_bucket_test.cpp
                         ikd_tree_knn_test.cpp)
frlio_add_gtest(frlio_map_tests
  SOURCES ${FRLIO_IKD_TREE_TESTS} local_map_test.cpp map_insertion_test.cpp
  LIBS frlio_map)
# The tree's portable k-NN path (FRLIO_IKD_SCALAR: no SSE2 lanes, as on a non-x86 flight
# computer) under the same tests; ctest names prefixed "scalar.".
if(FRLIO_BUILD_TESTS)
  add_executable(frlio_map_scalar_tests ${FRLIO_IKD_TREE_TESTS}
                                        ${PROJECT_SOURCE_DIR}/src/map/ikd_tree.cpp)
  target_include_directories(frlio_map_scalar_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(frlio_map_scalar_tests PRIVATE cxx_std_20)
  target_compile_definitions(frlio_map_scalar_tests PRIVATE FRLIO_IKD_SCALAR)
  target_link_libraries(frlio_map_scalar_tests PRIVATE Eigen3::Eigen GTest::gtest
                                                       GTest::gtest_main)
  frlio_set_warnings(frlio_map_scalar_tests)
  gtest_discover_tests(frlio_map_scalar_tests
    TEST_PREFIX "scalar."
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 300
    DISCOVERY_TIMEOUT 60)
endif()
# Long randomized soak (~2 min idle, ~7 min on a loaded 2-core VM): ctest -L slow -R IkdTreeSoak.
frlio_add_gtest(frlio_map_soak_tests
  SOURCES ikd_tree_soak_test.cpp
  LIBS frlio_map
  LABELS slow TIMEOUT 1200)
