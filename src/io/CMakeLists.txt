# frlio_io: message types + codecs, bag formats, plain files, config files. Each part is its own library.
add_subdirectory(files)    # frlio_io_files: TUM trajectories, PCD clouds, CSV
add_subdirectory(codec)    # frlio_io_codec: CDR, ROS 1 wire, .msg definitions, PointCloud2 access, conversions
add_subdirectory(mcap)     # frlio_io_mcap: MCAP reader/writer (ros2 profile)
add_subdirectory(rosbag2)  # frlio_io_bag: rosbag2 sqlite3 + directories/split bags + ROS 1 + factories
add_subdirectory(config)   # frlio_io_config: YAML config <-> parameter structs

add_library(frlio_io INTERFACE)
target_link_libraries(frlio_io INTERFACE frlio_io_files frlio_io_codec frlio_io_mcap frlio_io_bag frlio_io_config)
