# frlio_output: flight outputs as ROS 2 messages, and the recording sink that writes TUM/CSV files
# and an MCAP bag of a run.
frlio_add_library(frlio_output
  SOURCES ros_messages.cpp recording_sink.cpp flight_replay.cpp
  PUBLIC_DEPS frlio_runtime frlio_io_codec frlio_io_bag frlio_io_files frlio_io_config)
