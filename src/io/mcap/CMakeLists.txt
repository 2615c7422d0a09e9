# frlio_io_mcap: hand-written MCAP reader/writer (ros2 profile); zstd, LZ4 frame and zlib CRC
# from Debian (no Debian package provides MCAP itself).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FRLIO_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(FRLIO_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

frlio_add_library(frlio_io_mcap
  SOURCES mcap_writer.cpp mcap_reader.cpp mcap_compression.cpp mapped_file.cpp
  DEPS PkgConfig::FRLIO_ZSTD PkgConfig::FRLIO_LZ4 ZLIB::ZLIB)
