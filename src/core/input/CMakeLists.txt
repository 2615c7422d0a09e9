# frlio_core_input: scan accumulator, preprocessing, voxel downsample, sync parameters (Eigen only).
frlio_add_library(frlio_core_input
  SOURCES scan_accumulator.cpp preprocessor.cpp voxel_downsample.cpp
  PUBLIC_DEPS Eigen3::Eigen)
