# frlio_io_bag: rosbag2 sqlite3 storage, metadata.yaml, bag directories and split bags,
# ROS 1 bags (librosbag-storage), and the open_bag/create_bag factories.
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp REQUIRED)
# The ROS 1 linear scanner (fallback for unindexed bags) decompresses bz2 and LZ4-frame chunks.
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FRLIO_ROS1_LZ4 REQUIRED IMPORTED_TARGET liblz4)

frlio_add_library(frlio_io_bag
  SOURCES
    bag_metadata.cpp
    sqlite3_storage.cpp
    format_detect.cpp
    merge_reader.cpp
    ros1_reader.cpp
    ros1_scan.cpp
    ros1_linear_reader.cpp
    storage_file.cpp
    bag_directory.cpp
    open_bag.cpp
    bag_convert.cpp
  DEPS SQLite::SQLite3 yaml-cpp frlio_io_codec BZip2::BZip2 PkgConfig::FRLIO_ROS1_LZ4)

# MCAP storage comes from frlio_io_mcap; while that is still a header-only placeholder the
# factories report "MCAP support is not built".
get_target_property(_frlio_mcap_type frlio_io_mcap TYPE)
if(_frlio_mcap_type STREQUAL "INTERFACE_LIBRARY")
  target_compile_definitions(frlio_io_bag PRIVATE FRLIO_BAG_NO_MCAP)
else()
  target_link_libraries(frlio_io_bag PUBLIC frlio_io_mcap)
endif()

# ROS 1 bags: Debian's librosbag-storage-dev. Its .pc file is broken (interop.md §4), so use the
# catkin-style CMake config (needs -DPython3_EXECUTABLE=/usr/bin/python3 for ament) and fall back
# to the plain include/link line.
# frlio_librosbag carries the include/link line; the ROS 1 tests use it too (they write bags with
# librosbag to check the linear scanner against it).
add_library(frlio_librosbag INTERFACE)
target_link_libraries(frlio_io_bag PRIVATE frlio_librosbag)
if(FRLIO_WITH_ROS1)
  find_package(rosbag_storage QUIET)
  find_package(roscpp_serialization QUIET)
  if(rosbag_storage_FOUND AND roscpp_serialization_FOUND)
    target_include_directories(frlio_librosbag SYSTEM INTERFACE
      ${rosbag_storage_INCLUDE_DIRS} ${roscpp_serialization_INCLUDE_DIRS})
    target_link_libraries(frlio_librosbag INTERFACE ${rosbag_storage_LIBRARIES}
      ${roscpp_serialization_LIBRARIES})
    target_compile_definitions(frlio_librosbag INTERFACE FRLIO_HAVE_ROSBAG)
    message(STATUS "frlio_io_bag: ROS 1 bags via find_package(rosbag_storage)")
  else()
    find_path(FRLIO_ROSBAG_INCLUDE rosbag/bag.h)
    find_library(FRLIO_ROSBAG_LIB rosbag_storage)
    if(FRLIO_ROSBAG_INCLUDE AND FRLIO_ROSBAG_LIB)
      target_include_directories(frlio_librosbag SYSTEM INTERFACE
        /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils
        /usr/include/rcutils /usr/include/ament_index_cpp)
      target_link_libraries(frlio_librosbag INTERFACE rosbag_storage roscpp_serialization rostime
        cpp_common console_bridge boost_filesystem)
      target_compile_definitions(frlio_librosbag INTERFACE FRLIO_HAVE_ROSBAG)
      message(STATUS "frlio_io_bag: ROS 1 bags via the manual link line")
    else()
      message(WARNING "frlio_io_bag: librosbag-storage-dev not found; ROS 1 bags disabled")
    endif()
  endif()
endif()
