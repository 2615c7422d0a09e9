# Simulator throughput bench CLI (docs/results/sim.md): frlio_sim_bench [duration_s] [out_dir]
add_executable(frlio_sim_bench sim_bench.cpp)
target_link_libraries(frlio_sim_bench PRIVATE frlio_sim)
frlio_set_warnings(frlio_sim_bench)
