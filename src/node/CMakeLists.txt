#frlio_node : the live ROS 2 node(`frlio run`) : DDS inputs → FlightRuntime → DDS outputs.
frlio_add_library(frlio_node SOURCES sensor_inputs.cpp dds_output_sink.cpp node_status.cpp live_node.cpp
                      PUBLIC_DEPS frlio_dds frlio_runtime frlio_output frlio_pipeline
                          frlio_io_codec frlio_flight Threads::Threads)
