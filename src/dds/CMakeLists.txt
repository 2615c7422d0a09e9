# frlio_dds: ROS 2 on the wire via CycloneDDS. Topics carry the exact ROS 2 type names
# (pkg::msg::dds_::Name_, @final, keyless, XCDR1); samples move as our CDR bytes (io codec).
find_package(CycloneDDS REQUIRED)

# idlc-generated C descriptors of every supported ROS 2 type (compiled as C: g++ rejects
# _Alignof in the generated code).
idlc_generate(TARGET frlio_dds_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_types.idl
  DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
set_target_properties(frlio_dds_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

frlio_add_library(frlio_dds
  SOURCES
    ros2_names.cpp
    type_support.cpp
    qos.cpp
    participant.cpp
    endpoint_status.cpp
    topic_entities.cpp
    publisher.cpp
    sample_checks.cpp
    subscriber.cpp
    discovery.cpp
    px4_conversion.cpp
    echo_format.cpp
    bag_playback.cpp
  PUBLIC_DEPS frlio_io_codec frlio_io_bag frlio_flight
  DEPS frlio_dds_idl CycloneDDS::ddsc Eigen3::Eigen)
