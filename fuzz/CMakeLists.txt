# libFuzzer targets, one per parser (see frlio_add_fuzzer).
frlio_add_fuzzer(fuzz_io_codec_cdr SOURCES io_codec_cdr.cpp LIBS frlio_io_codec)
frlio_add_fuzzer(fuzz_io_codec_ros1 SOURCES io_codec_ros1.cpp LIBS frlio_io_codec)
frlio_add_fuzzer(fuzz_io_mcap_reader SOURCES io_mcap_reader.cpp LIBS frlio_io_mcap)
frlio_add_fuzzer(fuzz_io_bag_metadata SOURCES io_bag_metadata.cpp LIBS frlio_io_bag)
frlio_add_fuzzer(fuzz_io_bag_open SOURCES io_bag_open.cpp LIBS frlio_io_bag)
frlio_add_fuzzer(fuzz_io_files SOURCES io_files.cpp LIBS frlio_io_files)
frlio_add_fuzzer(fuzz_io_config_yaml SOURCES io_config_yaml.cpp LIBS frlio_io_config)
frlio_add_fuzzer(fuzz_core_input_accumulator SOURCES core_input_accumulator.cpp LIBS frlio_core_input)
