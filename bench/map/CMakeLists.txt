# frlio_map benchmarks: k-NN, insert, box delete on indoor-like maps vs brute force and a static
# nanoflann KD-tree (Debian libnanoflann-dev, header-only, used here only).
find_path(FRLIO_NANOFLANN_INCLUDE nanoflann.hpp)
frlio_add_benchmark(frlio_map_bench SOURCES map_bench.cpp LIBS frlio_map)
if(TARGET frlio_map_bench)
  if(FRLIO_NANOFLANN_INCLUDE)
    target_include_directories(frlio_map_bench SYSTEM PRIVATE ${FRLIO_NANOFLANN_INCLUDE})
    target_compile_definitions(frlio_map_bench PRIVATE FRLIO_HAVE_NANOFLANN=1)
  endif()
endif()
