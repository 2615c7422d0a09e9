// Internal: X-macro over the io::msg structs of the supported topic types (type_support.cpp), for
// explicit template instantiations and dispatch by type name. frlio_dds .cpp files only.
#pragma once

#define FRLIO_DDS_FOR_EACH_TOPIC_TYPE(X) \
  X(Imu)                                 \
  X(PointCloud2)                         \
  X(CustomMsg)                           \
  X(Odometry)                            \
  X(Path)                                \
  X(PoseStamped)                         \
  X(TFMessage)                           \
  X(DiagnosticArray)                     \
  X(VehicleOdometry)
