# frlio_eval: association, alignment, ATE/RPE, velocity, interval and dropout metrics, reports
# and plots; input loading from TUM/CSV files and (when the io bag libraries are built) bags.
set(_frlio_eval_sources
  statistics.cpp
  association.cpp
  alignment.cpp
  savitzky_golay.cpp
  trajectory_metrics.cpp
  velocity_metrics.cpp
  interval_stats.cpp
  dropout.cpp
  evaluate.cpp
  report_json.cpp
  report_markdown.cpp
  report_plots.cpp
  report_outputs.cpp
  inputs.cpp)

# Bag inputs need the real (non-placeholder) io bag and codec libraries.
set(_frlio_eval_bag OFF)
if(TARGET frlio_io_bag AND TARGET frlio_io_codec AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/inputs_bag.cpp)
  get_target_property(_bag_type frlio_io_bag TYPE)
  get_target_property(_codec_type frlio_io_codec TYPE)
  if(NOT _bag_type STREQUAL "INTERFACE_LIBRARY" AND NOT _codec_type STREQUAL "INTERFACE_LIBRARY")
    set(_frlio_eval_bag ON)
  endif()
endif()
if(_frlio_eval_bag)
  list(APPEND _frlio_eval_sources inputs_bag.cpp)
else()
  list(APPEND _frlio_eval_sources inputs_no_bag.cpp)
endif()

frlio_add_library(frlio_eval
  SOURCES ${_frlio_eval_sources}
  PUBLIC_DEPS Eigen3::Eigen
  DEPS frlio_io_files)
if(_frlio_eval_bag)
  target_link_libraries(frlio_eval PRIVATE frlio_io_bag frlio_io_codec)
endif()
