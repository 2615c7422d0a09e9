# libFuzzer targets, one per parser (see frlio_add_fuzzer).
frlio_add_fuzzer(fuzz_io_codec_cdr SOURCES io_codec_cdr.cpp LIBS frlio_io_codec)
frlio_add_fuzzer(fuzz_io_codec_ros1 SOURCES io_codec_ros1.cpp LIBS frlio_io_codec)
frlio_add_fuzzer(fuzz_io_mcap_reader SOURCES io_mcap_reader.cpp LIBS frlio_io_mcap)
