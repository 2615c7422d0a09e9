# Optional oracle test: our CDR bytes vs Cyclone DDS's serializer (needs CycloneDDS + idlc).
find_package(CycloneDDS QUIET CONFIG)
if(NOT CycloneDDS_FOUND OR NOT COMMAND idlc_generate)
  message(STATUS "frlio_io_codec_oracle_tests: CycloneDDS/idlc not found, skipped")
  return()
endif()
idlc_generate(TARGET frlio_codec_oracle_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/ros2_types.idl
              DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
frlio_add_gtest(frlio_io_codec_oracle_tests
  SOURCES test_cdr_cyclone_oracle.cpp
  LIBS frlio_io_codec frlio_codec_oracle_idl CycloneDDS::ddsc)
if(TARGET frlio_io_codec_oracle_tests)
  target_include_directories(frlio_io_codec_oracle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
endif()
