# frlio_pipeline: LioPipeline (accumulate → preprocess → estimate, with IMU/LiDAR sync), the bag
# source and the offline replay runner.
frlio_add_library(frlio_pipeline
  SOURCES lio_pipeline.cpp bag_source.cpp replay.cpp
  PUBLIC_DEPS frlio_core frlio_core_input frlio_io_config frlio_io_bag frlio_io_codec frlio_io_files)
