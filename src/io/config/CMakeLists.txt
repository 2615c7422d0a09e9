# frlio_io_config: YAML config (yaml-cpp) <-> FrlioConfig parameter structs.
find_package(yaml-cpp REQUIRED)
frlio_add_library(frlio_io_config
  SOURCES frlio_config.cpp config_yaml.cpp
  PUBLIC_DEPS frlio_core frlio_core_input
  DEPS yaml-cpp)
