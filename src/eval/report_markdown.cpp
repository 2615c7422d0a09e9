// Paper-style Markdown table (see report.hpp).
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "eval/report.hpp"

namespace frlio::eval {
namespace {

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

std::string axes(const Eigen::Vector3d& v, int decimals) {
  return num(v.x(), decimals) + " / " + num(v.y(), decimals) + " / " + num(v.z(), decimals);
}

using Cell = std::function<std::string(const EstimateResult&)>;

}  // namespace

std::string to_markdown(const EvalReport& report) {
  std::string md = "| Metric |";
  std::string rule = "|---|";
  for (const auto& r : report.estimates) {
    md += " " + r.label + " |";
    rule += "---:|";
  }
  md += "\n" + rule + "\n";
  const auto row = [&](const std::string& name, const Cell& cell) {
    md += "| " + name + " |";
    for (const auto& r : report.estimates) {
      md += ' ';
      md += cell(r);
      md += " |";
    }
    md += "\n";
  };
  const auto any = [&](const std::function<bool(const EstimateResult&)>& has) {
    for (const auto& r : report.estimates) {
      if (has(r)) return true;
    }
    return false;
  };
  row("Interval mean (ms)", [](const auto& r) { return num(r.header_intervals.mean_ms, 2); });
  row("Interval σ (ms)", [](const auto& r) { return num(r.header_intervals.std_ms, 2); });
  row("Interval p50 / p99 / max (ms)", [](const auto& r) {
    return num(r.header_intervals.p50_ms, 2) + " / " + num(r.header_intervals.p99_ms, 2) + " / " +
           num(r.header_intervals.max_ms, 2);
  });
  row("Rate (Hz)", [](const auto& r) { return num(r.header_intervals.rate_hz, 1); });
  if (any([](const auto& r) { return r.receive_intervals.has_value(); })) {
    row("Receive interval mean / σ / p99 (ms)", [](const auto& r) {
      if (!r.receive_intervals) return std::string("–");
      return num(r.receive_intervals->mean_ms, 2) + " / " + num(r.receive_intervals->std_ms, 2) +
             " / " + num(r.receive_intervals->p99_ms, 2);
    });
  }
  row("ATE RMSE (cm)", [](const auto& r) { return num(r.ate.translation_m.rmse * 100, 1); });
  row("ATE mean (cm)", [](const auto& r) { return num(r.ate.translation_m.mean * 100, 1); });
  row("ATE median (cm)", [](const auto& r) { return num(r.ate.translation_m.median * 100, 1); });
  row("ATE max (cm)", [](const auto& r) { return num(r.ate.translation_m.max * 100, 1); });
  row("ATE σ (cm)", [](const auto& r) { return num(r.ate.translation_m.std * 100, 1); });
  row("ATE rotation RMSE (deg)", [](const auto& r) { return num(r.ate.rotation_deg.rmse, 2); });
  row("Tilt vs gravity RMSE / max (deg; unaligned, gt z up)",
      [](const auto& r) { return num(r.tilt_deg.rmse, 3) + " / " + num(r.tilt_deg.max, 3); });
  if (any([](const auto& r) { return r.ate_rmse_whole_alignment_m.has_value(); })) {
    row("ATE RMSE, whole-flight alignment (cm; reference)", [](const auto& r) {
      return r.ate_rmse_whole_alignment_m ? num(*r.ate_rmse_whole_alignment_m * 100, 1)
                                          : std::string("–");
    });
  }
  const size_t deltas = report.estimates.empty() ? 0 : report.estimates.front().rpe.size();
  for (size_t k = 0; k < deltas; ++k) {
    const std::string d = num(report.estimates.front().rpe[k].delta_s, 2);
    row("RPE " + d + " s RMSE (cm)", [k](const auto& r) {
      return k < r.rpe.size() ? num(r.rpe[k].translation_m.rmse * 100, 1) : std::string("–");
    });
    row("RPE " + d + " s rotation RMSE (deg)", [k](const auto& r) {
      return k < r.rpe.size() ? num(r.rpe[k].rotation_deg.rmse, 2) : std::string("–");
    });
  }
  if (any([](const auto& r) { return r.velocity_vs_mocap.has_value(); })) {
    row("v_b RMSE x / y / z vs mocap SG (m/s)", [](const auto& r) {
      return r.velocity_vs_mocap ? axes(r.velocity_vs_mocap->rmse_mps, 3) : std::string("–");
    });
    row("v_b peak-to-peak x / y / z (m/s)", [](const auto& r) {
      return r.velocity_vs_mocap ? axes(r.velocity_vs_mocap->est_peak_to_peak_mps, 2)
                                 : std::string("–");
    });
  }
  if (any([](const auto& r) { return r.velocity_vs_sim.has_value(); })) {
    row("v_b RMSE x / y / z vs simulator (m/s)", [](const auto& r) {
      return r.velocity_vs_sim ? axes(r.velocity_vs_sim->rmse_mps, 3) : std::string("–");
    });
  }
  if (any([](const auto& r) { return r.filter_noise.has_value(); })) {
    row("Removed by filter σ x / y / z (cm/s)", [](const auto& r) {
      return r.filter_noise ? axes(r.filter_noise->removed_std_mps * 100, 1) : std::string("–");
    });
    row("v_z peak-to-peak raw → filtered (m/s)", [](const auto& r) {
      return r.filter_noise ? num(r.filter_noise->raw_peak_to_peak_mps.z(), 2) + " → " +
                                  num(r.filter_noise->filtered_peak_to_peak_mps.z(), 2)
                            : std::string("–");
    });
  }
  const size_t dropouts = report.estimates.empty() ? 0 : report.estimates.front().dropouts.size();
  for (size_t k = 0; k < dropouts; ++k) {
    const std::string name = "Dropout " + std::to_string(k + 1);
    row(name + " drift (m)", [k](const auto& r) { return num(r.dropouts[k].drift_m, 3); });
    row(name + " max error in window (m)",
        [k](const auto& r) { return num(r.dropouts[k].max_error_in_window_m, 3); });
    row(name + " re-convergence (s)", [k](const auto& r) {
      return r.dropouts[k].reconverge_s ? num(*r.dropouts[k].reconverge_s, 2)
                                        : std::string("never");
    });
    row(name + " re-convergence (scan corrections)", [k](const auto& r) {
      const auto& d = r.dropouts[k];
      if (!d.reconverge_s) return std::string("never");
      return d.reconverge_corrections ? std::to_string(*d.reconverge_corrections)
                                      : std::string("– (no correction ages)");
    });
  }
  row("Poses / associated",
      [](const auto& r) { return std::to_string(r.poses) + " / " + std::to_string(r.associated); });
  md += "\nAlignment: ";
  if (!report.estimates.empty()) {
    const auto& a = report.estimates.front().alignment;
    md += to_string(a.mode);
    if (a.mode == AlignMode::kOnsetWindow) {
      md += report.onset.found
                ? " (SE(3) least squares over the first " +
                      num(static_cast<double>(a.window.end_ns - a.window.start_ns) * 1e-9, 1) +
                      " s after motion onset at t = " +
                      num(static_cast<double>(report.onset.t_ns - report.gt_span.start_ns) * 1e-9,
                          2) +
                      " s)"
                : " (no motion onset found)";
    }
  }
  md += "\n";
  bool header = false;
  const auto warn = [&](const std::string& who, const std::string& w) {
    if (!header) md += "\nWarnings:\n";
    header = true;
    md += "- " + who + w + "\n";
  };
  for (const auto& w : report.warnings) warn("", w);
  for (const auto& r : report.estimates) {
    for (const auto& w : r.warnings) warn(r.label + ": ", w);
  }
  return md;
}

}  // namespace frlio::eval
