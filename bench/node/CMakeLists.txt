# node_latency: the live node on loopback with mapping running (plain CLI, forks a driver process).
if(NOT FRLIO_WITH_DDS)
  return()
endif()
add_executable(node_latency node_latency.cpp)
target_link_libraries(node_latency PRIVATE frlio_node frlio_sim frlio_io_config)
frlio_set_warnings(node_latency)
