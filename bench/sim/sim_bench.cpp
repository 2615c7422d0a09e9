// Simulator throughput: generate a flight (streaming, nothing kept) and optionally write it as a
// bag; reports wall and CPU seconds. Usage: frlio_sim_bench [duration_s] [out_dir]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim/flight.hpp"
#include "sim/flight_output.hpp"

namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  frlio::sim::FlightConfig c;
  c.scene = "arena";
  c.trajectory = "figure8";
  c.duration_s = argc > 1 ? std::atof(argv[1]) : 60.0;
  c.lidar_message_rate_hz = 100.0;
  {
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    frlio::sim::FlightGenerator gen(c);
    frlio::sim::SimStep step;
    uint64_t points = 0, imu = 0, packets = 0;
    while (gen.next(step)) {
      imu += step.imu.size();
      packets += step.lidar.size();
      for (const auto& l : step.lidar) points += l.msg.packet.points.size();
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    std::printf(
        "generate: %.0f s arena figure8, %llu packets, %llu points, %llu imu: wall %.2f s, cpu "
        "%.2f s (%.0f points/cpu-s)\n",
        c.duration_s, static_cast<unsigned long long>(packets),
        static_cast<unsigned long long>(points), static_cast<unsigned long long>(imu), wall,
        cpu_seconds() - c0, points / (cpu_seconds() - c0));
  }
  if (argc > 2) {
    const std::string out = argv[2];
    std::filesystem::remove_all(out);
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    frlio::sim::FlightOutputOptions o;
    o.out_dir = out;
    const auto s = frlio::sim::write_flight(c, o);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    std::printf("write_flight (MCAP zstd): %llu lidar msgs: wall %.2f s, cpu %.2f s\n",
                static_cast<unsigned long long>(s.lidar_messages), wall, cpu_seconds() - c0);
  }
  return 0;
}
