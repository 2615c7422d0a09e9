# frlio_runtime: the threads (IMU path, mapping path, path throttle), the deterministic runtime with
# modelled latency, and the run report. Wires frlio_pipeline and frlio_flight.
frlio_add_library(frlio_runtime
  SOURCES flight_runtime.cpp deterministic_runtime.cpp latency_histogram.cpp run_report.cpp
          scan_outputs.cpp bag_player.cpp realtime_threads.cpp cpu_keep_awake.cpp
  PUBLIC_DEPS frlio_flight frlio_pipeline Threads::Threads)
