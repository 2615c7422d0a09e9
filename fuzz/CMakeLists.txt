# libFuzzer targets, one per parser (see frlio_add_fuzzer).
