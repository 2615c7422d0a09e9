# Tests of the io libraries, one folder per library.
foreach(part files codec mcap bag config)
  add_subdirectory(${part})
endforeach()
