// RunReport as Markdown and JSON.
#include "runtime/run_report.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <sstream>

namespace frlio::runtime {

ThreadUsage ThreadUsage::now() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  const auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return ThreadUsage{u.ru_minflt, u.ru_majflt, u.ru_nvcsw, u.ru_nivcsw,
                     seconds(u.ru_utime) + seconds(u.ru_stime)};
}

ThreadUsage ThreadUsage::operator-(const ThreadUsage& earlier) const {
  return ThreadUsage{minor_faults - earlier.minor_faults, major_faults - earlier.major_faults,
                     voluntary_switches - earlier.voluntary_switches,
                     involuntary_switches - earlier.involuntary_switches, cpu_s - earlier.cpu_s};
}

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

namespace {
std::string latency_row(const char* name, const LatencySummary& s) {
  char buf[256];
  // Percentiles from the log bins (a run longer than the kept samples) are marked "≤".
  const char* le = s.exact ? "" : "≤ ";
  std::snprintf(buf, sizeof(buf), "| %s | %llu | %.1f | %.1f | %s%.1f | %s%.1f | %s%.1f | %.1f |\n",
                name, static_cast<unsigned long long>(s.count), s.mean_us, s.stddev_us, le,
                s.p50_us, le, s.p99_us, le, s.p999_us, s.max_us);
  return buf;
}
std::string latency_json(const LatencySummary& s) {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "{\"count\": %llu, \"mean_us\": %.3f, \"stddev_us\": %.3f, \"p50_us\": %.3f, "
                "\"p99_us\": %.3f, \"p999_us\": %.3f, \"max_us\": %.3f, \"exact\": %s}",
                static_cast<unsigned long long>(s.count), s.mean_us, s.stddev_us, s.p50_us,
                s.p99_us, s.p999_us, s.max_us, s.exact ? "true" : "false");
  return buf;
}
}  // namespace

std::string to_markdown(const RunReport& r) {
  std::ostringstream os;
  os << "| quantity | value |\n|---|---|\n";
  os << "| runtime | " << (r.threaded ? "threaded (IMU, mapping, path threads)" : "deterministic")
     << " |\n";
  os << "| IMU samples | " << r.imu_samples << " |\n";
  os << "| IMU samples after the first anchor | " << r.imu_after_first_anchor << " |\n";
  os << "| odometry outputs | " << r.outputs << " |\n";
  os << "| missed (IMU-rate mode) | " << r.missed << " |\n";
  os << "| queue drops (IMU / mapping) | " << r.imu_queue_dropped << " / "
     << r.mapping_queue_dropped << " |\n";
  os << "| paths published | " << r.paths_published << " |\n";
  os << "| anchors taken / guarded / chains | " << r.propagator.anchors_taken << " / "
     << r.propagator.anchors_guarded << " / " << r.propagator.chains << " |\n";
  if (r.threaded) {
    os << "| anchors applied between samples (off the latency path) | " << r.anchors_while_waiting
       << " |\n";
  }
  const auto& h = r.propagator.outputs_by_health;
  os << "| outputs by health: corrected / degraded / imu_only / invalid | " << h[0] << " / " << h[3]
     << " / " << h[1] << " / " << h[2] << " |\n";
  os << "| scans processed | " << r.pipeline.scans_processed << " |\n";
  os << "| output resets (reset counter) | " << r.resets << " |\n";
  os << "| wall time (s) | " << r.wall_s << " |\n";
  os << "| peak RSS (MB) | " << r.peak_rss_kb / 1024.0 << " |\n";
  if (r.threaded) {
    os << "| IMU thread: SCHED_FIFO / pinned / samples taken by polling | "
       << (r.imu_thread_fifo ? "yes" : "no") << " / " << (r.imu_thread_pinned ? "yes" : "no")
       << " / " << r.imu_polled << " |\n";
    os << "| IMU thread's CPU kept awake (SCHED_IDLE spinner) | "
       << (r.cpu_kept_awake ? "yes" : "no") << " |\n";
    const ThreadUsage& u = r.imu_thread_usage;
    os << "| IMU thread: page faults minor / major, context switches voluntary / involuntary | "
       << u.minor_faults << " / " << u.major_faults << ", " << u.voluntary_switches << " / "
       << u.involuntary_switches << " |\n";
    os << "| IMU thread: CPU time (s, share of one core) | " << u.cpu_s << " ("
       << (r.wall_s > 0 ? 100.0 * u.cpu_s / r.wall_s : 0.0) << " %) |\n";
  }
  if (!r.notes.empty()) os << "| notes | " << r.notes << " |\n";
  os << "\n| distribution (µs) | n | mean | σ | p50 | p99 | p99.9 | max |\n"
        "|---|---|---|---|---|---|---|---|\n";
  if (r.threaded) {
    os << latency_row("IMU arrival → publish", r.imu_to_publish);
    os << latency_row("  of which arrival → taken (wake-up)", r.imu_wait);
    os << latency_row("    wake-up of samples taken by polling", r.imu_wait_polled);
    os << latency_row("    wake-up of samples taken after blocking", r.imu_wait_blocked);
    os << latency_row("  of which taken → published (processing)", r.imu_processing);
    os << latency_row("    stage: apply a new anchor (each one; on the path or between)",
                      r.imu_anchor);
    os << latency_row("    stage: propagate + filter", r.imu_propagate);
    os << latency_row("    stage: sink (record / publish)", r.imu_sink);
    os << latency_row("wall inter-publish interval", r.publish_interval);
    if (r.arrival_interval.count > 0) {
      os << latency_row("  the same samples' inter-arrival interval (the source's timing)",
                        r.arrival_interval);
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "|   publish − arrival interval (what the runtime adds) | %llu | %.1f | %.1f | "
                    "– | – | – | – |\n",
                    static_cast<unsigned long long>(r.arrival_interval.count),
                    r.interval_added_mean_us, r.interval_added_stddev_us);
      os << buf;
    }
    if (r.source_schedule_interval_stddev_us >= 0 && r.source_wakeup_added_stddev_us >= 0) {
      char buf[200];
      std::snprintf(buf, sizeof(buf),
                    "|     of the arrivals: the bag's schedule / what the player's wake-ups add "
                    "(σ only) | – | – | %.1f / %.1f | – | – | – | – |\n",
                    r.source_schedule_interval_stddev_us, r.source_wakeup_added_stddev_us);
      os << buf;
    }
    os << latency_row("anchor hand-over", r.anchor_handover);
  }
  os << latency_row("scan processing", r.scan_total);
  return os.str();
}

std::string to_json(const RunReport& r) {
  std::ostringstream os;
  os << "{\n  \"threaded\": " << (r.threaded ? "true" : "false")
     << ",\n  \"imu_samples\": " << r.imu_samples
     << ",\n  \"imu_after_first_anchor\": " << r.imu_after_first_anchor
     << ",\n  \"outputs\": " << r.outputs << ",\n  \"missed\": " << r.missed
     << ",\n  \"imu_queue_dropped\": " << r.imu_queue_dropped
     << ",\n  \"mapping_queue_dropped\": " << r.mapping_queue_dropped
     << ",\n  \"paths_published\": " << r.paths_published
     << ",\n  \"anchors_taken\": " << r.propagator.anchors_taken
     << ",\n  \"anchors_guarded\": " << r.propagator.anchors_guarded
     << ",\n  \"chains\": " << r.propagator.chains
     << ",\n  \"outputs_corrected\": " << r.propagator.outputs_by_health[0]
     << ",\n  \"outputs_degraded\": " << r.propagator.outputs_by_health[3]
     << ",\n  \"outputs_imu_only\": " << r.propagator.outputs_by_health[1]
     << ",\n  \"outputs_invalid\": " << r.propagator.outputs_by_health[2]
     << ",\n  \"scans_processed\": " << r.pipeline.scans_processed
     << ",\n  \"resets\": " << r.resets
     << ",\n  \"imu_thread_fifo\": " << (r.imu_thread_fifo ? "true" : "false")
     << ",\n  \"imu_thread_pinned\": " << (r.imu_thread_pinned ? "true" : "false")
     << ",\n  \"cpu_kept_awake\": " << (r.cpu_kept_awake ? "true" : "false")
     << ",\n  \"imu_polled\": " << r.imu_polled
     << ",\n  \"anchors_while_waiting\": " << r.anchors_while_waiting
     << ",\n  \"wall_s\": " << r.wall_s << ",\n  \"peak_rss_kb\": " << r.peak_rss_kb
     << ",\n  \"imu_to_publish\": " << latency_json(r.imu_to_publish)
     << ",\n  \"imu_wait\": " << latency_json(r.imu_wait)
     << ",\n  \"imu_wait_polled\": " << latency_json(r.imu_wait_polled)
     << ",\n  \"imu_wait_blocked\": " << latency_json(r.imu_wait_blocked)
     << ",\n  \"imu_processing\": " << latency_json(r.imu_processing)
     << ",\n  \"imu_anchor\": " << latency_json(r.imu_anchor)
     << ",\n  \"imu_propagate\": " << latency_json(r.imu_propagate)
     << ",\n  \"imu_sink\": " << latency_json(r.imu_sink)
     << ",\n  \"imu_thread_minor_faults\": " << r.imu_thread_usage.minor_faults
     << ",\n  \"imu_thread_major_faults\": " << r.imu_thread_usage.major_faults
     << ",\n  \"imu_thread_voluntary_switches\": " << r.imu_thread_usage.voluntary_switches
     << ",\n  \"imu_thread_involuntary_switches\": " << r.imu_thread_usage.involuntary_switches
     << ",\n  \"imu_thread_cpu_s\": " << r.imu_thread_usage.cpu_s
     << ",\n  \"publish_interval\": " << latency_json(r.publish_interval)
     << ",\n  \"arrival_interval\": " << latency_json(r.arrival_interval)
     << ",\n  \"interval_added_mean_us\": " << r.interval_added_mean_us
     << ",\n  \"interval_added_stddev_us\": " << r.interval_added_stddev_us
     << ",\n  \"source_schedule_interval_stddev_us\": " << r.source_schedule_interval_stddev_us
     << ",\n  \"source_wakeup_added_stddev_us\": " << r.source_wakeup_added_stddev_us
     << ",\n  \"anchor_handover\": " << latency_json(r.anchor_handover)
     << ",\n  \"scan_total\": " << latency_json(r.scan_total) << "\n}\n";
  return os.str();
}

}  // namespace frlio::runtime
