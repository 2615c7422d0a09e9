// Report outputs: JSON, the paper-style Markdown table, gnuplot plots, and the one-call wrapper.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "eval/evaluate.hpp"

namespace frlio::eval {

/// Machine-readable report (SI units in key names: _m, _deg, _ms, _mps, _s). NaN → null.
std::string to_json(const EvalReport& report);

/// Paper-style table (one column per estimate; cm, deg, ms, m/s), followed by warnings.
std::string to_markdown(const EvalReport& report);

struct PlotOptions {
  std::string gnuplot = "gnuplot";  ///< executable; looked up on PATH
  bool run_gnuplot = true;          ///< false: write data + scripts only
};

struct PlotOutputs {
  bool gnuplot_ran = false;
  std::vector<std::string> scripts;  ///< .gp files written
  std::vector<std::string> images;   ///< .png/.svg files gnuplot produced
  std::vector<std::string> warnings;
};

/// Writes plot data (*.dat) and gnuplot scripts (*.gp) into dir, then runs gnuplot on each
/// (PNG via pngcairo, SVG). When gnuplot is missing or fails, a warning says so and the data and
/// scripts stay. Figures: intervals (Fig. 3, log y), trajectory xy/xz, body velocity per axis
/// (Fig. 4), dropout position traces (Fig. 5), ATE over time.
PlotOutputs write_plots(const EvalReport& report, const GroundTruth& gt, const std::string& dir,
                        const PlotOptions& options = {});

struct OutputOptions {
  std::string dir;  ///< created when missing
  bool plots = true;
  PlotOptions plot;
};

struct WrittenOutputs {
  std::string json_path;
  std::string markdown_path;
  PlotOutputs plots;
};

/// Writes report.json, report.md and (optionally) plots into options.dir. Throws
/// std::runtime_error naming the path when a file cannot be written.
WrittenOutputs write_outputs(const EvalReport& report, const GroundTruth& gt,
                             const OutputOptions& options);

/// evaluate() then write_outputs(): the one call for apps and demo scripts.
EvalReport evaluate_and_write(const GroundTruth& gt, std::span<const Estimate> estimates,
                              const EvalConfig& config, const OutputOptions& output,
                              WrittenOutputs* written = nullptr);

}  // namespace frlio::eval
