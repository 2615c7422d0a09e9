// Offline replay of a bag through LioPipeline: trajectory (TUM), map (PCD), per-scan CSV, summary.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/config/frlio_config.hpp"
#include "pipeline/bag_source.hpp"
#include "pipeline/lio_pipeline.hpp"

namespace frlio::pipeline {

struct ReplayOptions {
  std::string bag_path;
  io::FrlioConfig config;
  std::string out_dir;  ///< created if missing; trajectory.tum, scans.csv, map.pcd, config.yaml
  /// Called now and then with the fraction of the bag read (0..1) and scans processed so far.
  std::function<void(double fraction, int64_t scans)> progress;
};

/// Distribution of one per-scan time, ms.
struct TimingSummary {
  double mean = 0, p50 = 0, p90 = 0, p99 = 0, max = 0;
};

struct ReplaySummary {
  int64_t scans = 0;    ///< processed by the estimator
  int64_t updated = 0;  ///< kOk or kDegraded
  int64_t degraded = 0;
  int64_t failures = 0;  ///< kNoEffectivePoints, kTooFewPoints, kImuGap, kStaleScan
  int64_t poses_written = 0;
  int64_t map_points = 0;
  std::vector<std::pair<std::string, int64_t>> status_counts;  ///< non-zero, by name
  TimingSummary total_ms;  ///< preprocess + estimator, per scan (wall)
  TimingSummary cpu_ms;    ///< the same, thread CPU time
  TimingSummary preprocess_ms, deskew_ms, downsample_ms, update_ms, map_ms;  ///< wall
  double wall_s = 0;           ///< whole replay incl. reading and writing
  double data_s = 0;           ///< bag duration
  double realtime_factor = 0;  ///< data_s / wall_s (> 1: faster than real time)
  PipelineStats pipeline;
  core::AccumulatorStats accumulator;
  SourceStats source;
  std::string lidar_type;
  std::vector<std::string> issues;  ///< decode problems and bag issues (bounded)
};

/// Runs the whole replay, single-threaded and deterministic (identical trajectory and map for the
/// same input). Throws io::BagError / std::runtime_error (bag, topics) and io::FileError (outputs).
ReplaySummary run_replay(const ReplayOptions& options);

/// Human-readable summary (several lines, ends with a newline).
std::string format_summary(const ReplaySummary& summary);

/// Nearest-rank percentile (q in [0, 1]) of unsorted values; 0 for none.
double percentile(std::vector<double> values, double q);

}  // namespace frlio::pipeline
