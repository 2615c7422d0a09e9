# frlio_wakeup_probe: how late this machine wakes a pinned SCHED_FIFO thread on a 200 Hz schedule
# (the floor under the wall-interval σ of the real-time replay; a CLI, not Google Benchmark).
add_executable(frlio_wakeup_probe wakeup_probe.cpp)
target_link_libraries(frlio_wakeup_probe PRIVATE frlio_runtime)
frlio_set_warnings(frlio_wakeup_probe)
