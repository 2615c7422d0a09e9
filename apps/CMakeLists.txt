# The `frlio` executable. Each subcommand family lives in its own cmd_*.cpp, compiled when present.
find_package(CLI11 REQUIRED)
add_executable(frlio main.cpp)
target_link_libraries(frlio PRIVATE CLI11::CLI11 Threads::Threads)
target_compile_features(frlio PRIVATE cxx_std_20)
frlio_set_warnings(frlio)

# name -> libraries the command needs
set(_frlio_cmds
  "bag|frlio_io"
  "sim|frlio_sim;frlio_io"
  "eval|frlio_eval;frlio_io"
  "replay|frlio_output;frlio_pipeline;frlio_runtime;frlio_flight;frlio_core;frlio_core_input;frlio_map;frlio_io;frlio_eval")
if(FRLIO_WITH_DDS)
  list(APPEND _frlio_cmds "dds|frlio_dds;frlio_runtime;frlio_flight;frlio_core;frlio_io")
  list(APPEND _frlio_cmds "run|frlio_node;frlio_dds;frlio_io")
endif()
foreach(entry IN LISTS _frlio_cmds)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 cmd)
  list(REMOVE_AT parts 0)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd}.cpp)
    string(TOUPPER ${cmd} CMD)
    target_sources(frlio PRIVATE cmd_${cmd}.cpp)
    target_compile_definitions(frlio PRIVATE FRLIO_HAS_${CMD}_CMD)
    target_link_libraries(frlio PRIVATE ${parts})
  endif()
endforeach()

# The command line end to end (sim → bag info → replay → eval), as a user runs it.
if(FRLIO_BUILD_TESTS)
  add_test(NAME cli_end_to_end
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/end_to_end.sh $<TARGET_FILE:frlio>
                   ${PROJECT_BINARY_DIR}/cli_end_to_end)
  set_tests_properties(cli_end_to_end PROPERTIES LABELS "e2e" TIMEOUT 300)
endif()
