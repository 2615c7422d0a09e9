# frlio_map: incremental k-d tree (ikd-Tree operations), local map cube, insertion policy.
# Depends only on Eigen (style.md).
frlio_add_library(frlio_map
  SOURCES ikd_tree.cpp local_map.cpp map_insertion.cpp
  PUBLIC_DEPS Eigen3::Eigen)
