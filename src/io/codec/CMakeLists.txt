# frlio_io_codec: CDR (XCDR1) and ROS 1 wire codecs for io::msg structs, .msg definitions,
# PointCloud2 typed access and conversions to the estimator's sensor types.
frlio_add_library(frlio_io_codec
  SOURCES
    decode_result.cpp
    wire_stream.cpp
    cdr.cpp
    ros1.cpp
    message_definitions.cpp
    point_cloud2_access.cpp
    sensor_conversions.cpp
  PUBLIC_DEPS Eigen3::Eigen)
