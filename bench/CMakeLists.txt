# Benchmarks, one folder per module (Google Benchmark programs and bench CLIs).
foreach(module core map io sim eval flight dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    if(NOT module STREQUAL "dds" OR FRLIO_WITH_DDS)
      add_subdirectory(${module})
    endif()
  endif()
endforeach()
