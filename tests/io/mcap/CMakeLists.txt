# Tests of frlio_io_mcap: round trips, byte layout, corruption, typed CDR and the JS cross-check
# (tests/io/mcap_js; skips itself when node or its node_modules are missing).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FRLIO_TEST_ZSTD REQUIRED IMPORTED_TARGET libzstd)
frlio_add_gtest(frlio_io_mcap_tests
  SOURCES mcap_roundtrip_test.cpp mcap_layout_test.cpp mcap_corruption_test.cpp
          mcap_typed_test.cpp
  LIBS frlio_io_mcap frlio_io_codec ZLIB::ZLIB PkgConfig::FRLIO_TEST_ZSTD)
