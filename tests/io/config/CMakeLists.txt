# Tests of frlio_io (config).
frlio_add_gtest(frlio_io_config_tests
  SOURCES config_yaml_test.cpp config_validate_test.cpp
  LIBS frlio_io_config)
