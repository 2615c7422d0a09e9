// run_replay: bag → LioPipeline → files, with timing statistics.
#include "pipeline/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>

#include <Eigen/Geometry>

#include "io/config/config_yaml.hpp"
#include "io/files/csv.hpp"
#include "io/files/file_error.hpp"
#include "io/files/pcd.hpp"
#include "io/files/tum.hpp"
#include "pipeline/config_bridge.hpp"

namespace frlio::pipeline {
namespace {

constexpr core::ScanStatus kAllStatuses[] = {
    core::ScanStatus::kInitialising,       core::ScanStatus::kInitialised,
    core::ScanStatus::kRejectedInitMotion, core::ScanStatus::kRejectedInitAccel,
    core::ScanStatus::kMapInitialised,     core::ScanStatus::kOk,
    core::ScanStatus::kDegraded,           core::ScanStatus::kNoEffectivePoints,
    core::ScanStatus::kTooFewPoints,       core::ScanStatus::kImuGap,
    core::ScanStatus::kStaleScan};

bool is_failure(core::ScanStatus s) {
  return s == core::ScanStatus::kNoEffectivePoints || s == core::ScanStatus::kTooFewPoints ||
         s == core::ScanStatus::kImuGap || s == core::ScanStatus::kStaleScan;
}

TimingSummary summarise(const std::vector<double>& v) {
  TimingSummary t;
  if (v.empty()) return t;
  t.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  t.p50 = percentile(v, 0.50);
  t.p90 = percentile(v, 0.90);
  t.p99 = percentile(v, 0.99);
  t.max = *std::max_element(v.begin(), v.end());
  return t;
}

const std::vector<std::string> kCsvColumns = {"t_s",
                                              "status",
                                              "flags",
                                              "packets",
                                              "raw_points",
                                              "preprocessed",
                                              "downsampled",
                                              "effective",
                                              "iterations",
                                              "converged",
                                              "min_eig_position",
                                              "min_eig_rotation",
                                              "preprocess_ms",
                                              "propagate_ms",
                                              "deskew_ms",
                                              "update_ms",
                                              "map_ms",
                                              "total_ms",
                                              "map_points",
                                              "imu_samples",
                                              "downsample_ms",
                                              "cpu_ms",
                                              "weak_axis_x",
                                              "weak_axis_y",
                                              "weak_axis_z",
                                              "weak_axis_information",
                                              "weak_axis_facing_points",
                                              "b_g_x",
                                              "b_g_y",
                                              "b_g_z",
                                              "b_a_x",
                                              "b_a_y",
                                              "b_a_z",
                                              "g_x",
                                              "g_y",
                                              "g_z",
                                              "standstill"};

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
  const size_t i = rank < 1.0 ? 0 : static_cast<size_t>(rank) - 1;
  return values[std::min(i, values.size() - 1)];
}

ReplaySummary run_replay(const ReplayOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  const io::FrlioConfig& cfg = options.config;
  std::filesystem::create_directories(options.out_dir);
  const std::filesystem::path dir(options.out_dir);
  {
    std::ofstream c(dir / "config.yaml");
    c << io::to_yaml(cfg);
  }

  BagSource source(options.bag_path, cfg.common.lid_topic, cfg.common.imu_topic,
                   point_time_policy(cfg.preprocess));
  LioPipeline pipeline(pipeline_params(cfg));
  io::TumWriter tum((dir / "trajectory.tum").string());
  io::CsvWriter csv((dir / "scans.csv").string(), kCsvColumns);

  ReplaySummary s;
  s.lidar_type = source.lidar_type_name();
  std::vector<double> total, cpu, pre, deskew, down, update, map;
  std::vector<double> row(kCsvColumns.size());
  pipeline.set_scan_observer([&](const ScanOutput& o) {
    const core::ScanResult& r = o.result;
    const core::ScanTimings& tm = r.timings;
    const double total_ms = o.preprocess_ms + tm.total_us * 1e-3;
    row = {static_cast<double>(o.end_ns) * 1e-9,
           static_cast<double>(static_cast<int>(r.status)),
           static_cast<double>(o.flags),
           static_cast<double>(o.packets),
           static_cast<double>(o.preprocess.input),
           static_cast<double>(o.preprocess.output),
           static_cast<double>(r.downsampled_points),
           static_cast<double>(r.effective_points),
           static_cast<double>(r.iterations),
           r.converged ? 1.0 : 0.0,
           r.min_eig_position,
           r.min_eig_rotation,
           o.preprocess_ms,
           tm.propagate_us * 1e-3,
           tm.deskew_us * 1e-3,
           tm.update_us * 1e-3,
           tm.map_us * 1e-3,
           total_ms,
           static_cast<double>(r.map_points),
           static_cast<double>(o.imu_samples_fed),
           tm.downsample_us * 1e-3,
           o.preprocess_cpu_ms + r.cpu_timings.total_us * 1e-3,
           r.weak_axis_position.x(),
           r.weak_axis_position.y(),
           r.weak_axis_position.z(),
           r.weak_axis_information,
           static_cast<double>(r.weak_axis_facing_points),
           r.state.b_g.x(),
           r.state.b_g.y(),
           r.state.b_g.z(),
           r.state.b_a.x(),
           r.state.b_a.y(),
           r.state.b_a.z(),
           r.state.g_w.x(),
           r.state.g_w.y(),
           r.state.g_w.z(),
           r.standstill ? 1.0 : 0.0};
    csv.write_row(row);
    total.push_back(total_ms);
    cpu.push_back(o.preprocess_cpu_ms + r.cpu_timings.total_us * 1e-3);
    pre.push_back(o.preprocess_ms);
    deskew.push_back(tm.deskew_us * 1e-3);
    down.push_back(tm.downsample_us * 1e-3);
    update.push_back(tm.update_us * 1e-3);
    map.push_back(tm.map_us * 1e-3);
    if (r.status == core::ScanStatus::kOk || r.status == core::ScanStatus::kDegraded) ++s.updated;
    if (r.status == core::ScanStatus::kDegraded) ++s.degraded;
    if (is_failure(r.status)) ++s.failures;
    if (core::has_state(r.status)) {
      const core::NavState& x = r.state;
      tum.write(x.t_ns, x.p_w_i, Eigen::Quaterniond(x.R_w_i).normalized());
      ++s.poses_written;
    }
  });

  SourceMessage m;
  int64_t n = 0;
  auto last_report = std::chrono::steady_clock::now();
  while (source.next(m)) {
    if (m.kind == SourceMessage::Kind::kImu) {
      pipeline.add_imu(m.imu);
    } else {
      pipeline.add_lidar(m.lidar);
    }
    if (options.progress && (++n & 63) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::milliseconds(100)) {
        options.progress(source.progress(), pipeline.stats().scans_processed);
        last_report = now;
      }
    }
  }
  pipeline.finish();
  if (options.progress) options.progress(1.0, pipeline.stats().scans_processed);
  tum.close();
  csv.close();

  if (cfg.pcd_save.pcd_save_en) {
    io::PcdCloud cloud;
    cloud.points = pipeline.estimator().map_points();
    s.map_points = static_cast<int64_t>(cloud.points.size());
    io::write_pcd((dir / "map.pcd").string(), cloud);
  }

  s.scans = pipeline.stats().scans_processed;
  for (core::ScanStatus st : kAllStatuses) {
    const int64_t c = pipeline.stats().status_counts[static_cast<size_t>(st)];
    if (c > 0) s.status_counts.emplace_back(std::string(core::to_string(st)), c);
  }
  s.total_ms = summarise(total);
  s.preprocess_ms = summarise(pre);
  s.cpu_ms = summarise(cpu);
  s.deskew_ms = summarise(deskew);
  s.downsample_ms = summarise(down);
  s.update_ms = summarise(update);
  s.map_ms = summarise(map);
  s.pipeline = pipeline.stats();
  s.accumulator = pipeline.accumulator_stats();
  s.source = source.stats();
  s.issues = source.issues();
  s.data_s = static_cast<double>(source.duration_ns()) * 1e-9;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  s.realtime_factor = s.wall_s > 0 ? s.data_s / s.wall_s : 0.0;
  {
    std::ofstream f(dir / "summary.txt");
    f << format_summary(s);
  }
  return s;
}

std::string format_summary(const ReplaySummary& s) {
  char buf[512];
  std::string out;
  auto line = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof buf, fmt, args...);
    out += buf;
  };
  auto timing = [&](const char* name, const TimingSummary& t) {
    line("  %-12s mean %7.2f  p50 %7.2f  p90 %7.2f  p99 %7.2f  max %7.2f ms\n", name, t.mean, t.p50,
         t.p90, t.p99, t.max);
  };
  line("replay: %lld scans (%s), %lld updated, %lld degraded, %lld failures, %lld poses\n",
       static_cast<long long>(s.scans), s.lidar_type.c_str(), static_cast<long long>(s.updated),
       static_cast<long long>(s.degraded), static_cast<long long>(s.failures),
       static_cast<long long>(s.poses_written));
  out += "  status:";
  for (const auto& [name, count] : s.status_counts) out += " " + name + "=" + std::to_string(count);
  out += "\n";
  timing("per scan", s.total_ms);
  timing("preprocess", s.preprocess_ms);
  timing("per scan cpu", s.cpu_ms);
  timing("deskew", s.deskew_ms);
  timing("downsample", s.downsample_ms);
  timing("search+upd", s.update_ms);
  timing("map update", s.map_ms);
  line("  data %.2f s in %.2f s wall: real-time factor %.2fx\n", s.data_s, s.wall_s,
       s.realtime_factor);
  const PipelineStats& p = s.pipeline;
  line(
      "  imu: %lld in, %lld out-of-order, %lld duplicate, %lld invalid, %lld gaps (max %.1f ms), "
      "%lld clock jumps\n",
      static_cast<long long>(p.imu_in), static_cast<long long>(p.imu_out_of_order),
      static_cast<long long>(p.imu_duplicates), static_cast<long long>(p.imu_invalid),
      static_cast<long long>(p.imu_gaps), static_cast<double>(p.imu_gap_max_ns) * 1e-6,
      static_cast<long long>(p.imu_clock_jumps));
  const core::AccumulatorStats& a = s.accumulator;
  line(
      "  lidar: %lld packets, %lld scans (%lld short, %lld with gaps, %lld pass-through), %lld "
      "gaps, "
      "%lld duplicate, %lld out-of-order, %lld clock jumps\n",
      static_cast<long long>(a.packets_in), static_cast<long long>(a.scans_out),
      static_cast<long long>(a.short_scans), static_cast<long long>(a.gap_scans),
      static_cast<long long>(a.passthrough_scans), static_cast<long long>(a.gaps),
      static_cast<long long>(a.duplicate_packets), static_cast<long long>(a.out_of_order_packets),
      static_cast<long long>(a.clock_jumps_forward + a.clock_jumps_backward));
  line(
      "  sync: %lld dropped waiting for IMU, %lld stale, %lld before IMU, %lld short dropped, %lld "
      "at end\n",
      static_cast<long long>(p.scans_dropped_no_imu), static_cast<long long>(p.scans_dropped_stale),
      static_cast<long long>(p.scans_before_imu), static_cast<long long>(p.scans_dropped_short),
      static_cast<long long>(p.scans_at_finish));
  line(
      "  bag: %lld IMU + %lld LiDAR messages, %lld undecodable, %lld inconsistent, %lld points "
      "dropped\n",
      static_cast<long long>(s.source.imu_messages),
      static_cast<long long>(s.source.lidar_messages),
      static_cast<long long>(s.source.decode_failures),
      static_cast<long long>(s.source.inconsistent_messages),
      static_cast<long long>(s.source.dropped_points));
  if (s.map_points > 0) line("  map: %lld points\n", static_cast<long long>(s.map_points));
  return out;
}

}  // namespace frlio::pipeline
