# frlio_io_config: YAML config (yaml-cpp) <-> FrlioConfig parameter structs, plus the built-in
# default (config/mid360.yaml embedded at configure time).
find_package(yaml-cpp REQUIRED)
set(_frlio_default_cfg ${PROJECT_SOURCE_DIR}/config/mid360.yaml)
file(READ ${_frlio_default_cfg} FRLIO_DEFAULT_CONFIG_YAML)
configure_file(default_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_frlio_default_cfg})
frlio_add_library(frlio_io_config
  SOURCES frlio_config.cpp config_yaml.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp
  PUBLIC_DEPS frlio_core frlio_core_input frlio_flight
  DEPS yaml-cpp)
