# frlio_core: the estimator (owned by the estimator engineer) and, in input/, scan assembly and
# preprocessing (frlio_core_input). Keep the add_subdirectory line below.
add_subdirectory(input)

frlio_add_library(frlio_core
  SOURCES
    estimator_params.cpp
    so3.cpp
    s2.cpp
    nav_state.cpp
    imu_model.cpp
    imu_init.cpp
    scan_trajectory.cpp
    voxel_filter.cpp
    point_to_plane.cpp
    iterated_update.cpp
    scan_registration.cpp
    surface_memory.cpp
    point_budget.cpp
    standstill.cpp
    estimator.cpp
  PUBLIC_DEPS Eigen3::Eigen frlio_map)
