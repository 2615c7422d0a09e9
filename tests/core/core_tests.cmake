# Estimator tests (frlio_core). Sources by absolute path so this file can be included anywhere.
set(_d ${CMAKE_CURRENT_LIST_DIR})
frlio_add_gtest(frlio_core_tests
  SOURCES
    ${_d}/manifold_test.cpp
    ${_d}/imu_model_test.cpp
    ${_d}/imu_init_test.cpp
    ${_d}/point_to_plane_test.cpp
    ${_d}/deskew_test.cpp
    ${_d}/voxel_filter_test.cpp
    ${_d}/registration_test.cpp
    ${_d}/neighbour_reuse_test.cpp
    ${_d}/point_budget_test.cpp
    ${_d}/degeneracy_flag_test.cpp
    ${_d}/standstill_test.cpp
    ${_d}/estimator_test.cpp
    ${_d}/synthetic.cpp
  LIBS frlio_core frlio_map)
if(TARGET frlio_sim)
  frlio_add_gtest(frlio_core_sim_tests
    SOURCES ${_d}/estimator_sim_test.cpp
    LIBS frlio_core frlio_core_input frlio_map frlio_sim frlio_io_config
    TIMEOUT 300)
endif()
