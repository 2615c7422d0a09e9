// Plot data files and gnuplot scripts (PNG via pngcairo + SVG), and running gnuplot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "eval/report.hpp"

namespace frlio::eval {
namespace {

constexpr const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                   "#d62728", "#9467bd", "#8c564b"};

const char* color(size_t i) {
  return kColors[i % (sizeof(kColors) / sizeof(kColors[0]))];
}

std::string quote_shell(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string quote_gp(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

class DataFile {
 public:
  DataFile(const std::string& dir, const std::string& name) : path_(dir + "/" + name), out_(path_) {
    if (!out_) throw std::runtime_error(path_ + ": cannot open for writing");
  }
  void row(std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
      char buffer[32];
      if (std::isfinite(v))
        std::snprintf(buffer, sizeof(buffer), "%.9g", v);
      else
        std::snprintf(buffer, sizeof(buffer), "NaN");
      out_ << (first ? "" : " ") << buffer;
      first = false;
    }
    out_ << '\n';
  }
  void comment(const std::string& text) { out_ << "# " << text << '\n'; }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

struct Figure {
  std::string name;
  int width = 1200, height = 800;
  std::string body;  // gnuplot commands after the terminal/output lines
};

std::string terminal_block(const Figure& f, bool svg) {
  char buffer[256];
  if (svg) {
    std::snprintf(buffer, sizeof(buffer),
                  "set terminal svg size %d,%d dynamic noenhanced font 'Sans,12' background "
                  "rgb 'white'\nset output '%s.svg'\n",
                  f.width, f.height, f.name.c_str());
  } else {
    std::snprintf(buffer, sizeof(buffer),
                  "set terminal pngcairo size %d,%d noenhanced font 'Sans,11'\nset output "
                  "'%s.png'\n",
                  f.width, f.height, f.name.c_str());
  }
  return buffer;
}

constexpr const char* kStyle =
    "set encoding utf8\nset grid lc rgb '#d0d0d0' lw 0.5\nset border lc rgb '#404040'\n"
    "set key top right box opaque\nset tics nomirror\n";

double rel_s(int64_t t_ns, int64_t t0_ns) {
  return static_cast<double>(t_ns - t0_ns) * 1e-9;
}

std::string data_name(size_t i, const std::string& what) {
  return "est" + std::to_string(i) + "_" + what + ".dat";
}

}  // namespace

PlotOutputs write_plots(const EvalReport& report, const GroundTruth& gt, const std::string& dir,
                        const PlotOptions& options) {
  PlotOutputs out;
  std::filesystem::create_directories(dir);
  const int64_t t0 = report.gt_span.start_ns;
  const auto& ests = report.estimates;
  std::vector<Figure> figures;

  // Ground truth.
  {
    DataFile f(dir, "gt_traj.dat");
    f.comment("t_s x_m y_m z_m (ground truth)");
    for (const auto& p : gt.poses)
      f.row({rel_s(p.t_ns, t0), p.p_w_b.x(), p.p_w_b.y(), p.p_w_b.z()});
    f.close();
    DataFile v(dir, "gt_vel.dat");
    v.comment("t_s vx vy vz (body frame, mocap Savitzky-Golay derivative, m/s)");
    for (const auto& s : report.gt_body_velocity) {
      v.row({rel_s(s.t_ns, t0), s.v_b.x(), s.v_b.y(), s.v_b.z()});
    }
    v.close();
    if (!gt.velocity.empty()) {
      DataFile s(dir, "gt_vel_sim.dat");
      s.comment("t_s vx vy vz (body frame, simulator truth, m/s)");
      for (const auto& x : gt.velocity) s.row({rel_s(x.t_ns, t0), x.v_b.x(), x.v_b.y(), x.v_b.z()});
      s.close();
    }
  }

  // Per estimate: trajectory, ATE over time, intervals, velocity.
  double interval_hi_ms = 1.0;
  for (const auto& r : ests) {
    if (r.header_intervals.count == 0) continue;
    interval_hi_ms = std::max(interval_hi_ms,
                              std::min(r.header_intervals.max_ms, 4.0 * r.header_intervals.p99_ms));
  }
  interval_hi_ms *= 1.1;
  // Per-estimate bin width from the robust spread (p99 − p50)/5, so a 5 ms stream with 0.7 ms
  // jitter and a 100 ms stream are both resolved on one plot; ≥ 0.05 ms and ≤ range/100.
  const auto bin_width_ms = [&](const IntervalStats& s) {
    return std::clamp((s.p99_ms - s.p50_ms) / 5.0, 0.05, std::max(0.05, interval_hi_ms / 100.0));
  };
  for (size_t i = 0; i < ests.size(); ++i) {
    const auto& r = ests[i];
    DataFile traj(dir, data_name(i, "traj"));
    traj.comment("t_s x_m y_m z_m (aligned estimate: " + r.label + ")");
    for (const auto& p : r.aligned)
      traj.row({rel_s(p.t_ns, t0), p.p_w_b.x(), p.p_w_b.y(), p.p_w_b.z()});
    traj.close();
    DataFile ate(dir, data_name(i, "ate"));
    ate.comment("t_s ate_cm rot_deg");
    for (size_t k = 0; k < r.ate.t_ns.size(); ++k) {
      ate.row({rel_s(r.ate.t_ns[k], t0), r.ate.translation_error_m[k] * 100,
               r.ate.rotation_error_deg[k]});
    }
    ate.close();
    DataFile hist(dir, data_name(i, "intervals"));
    hist.comment("bin_center_ms count bin_width_ms (non-empty bins; the last holds all above)");
    if (r.header_intervals.count > 0) {
      const Histogram h = make_histogram(r.header_intervals.intervals_ms, 0.0, interval_hi_ms,
                                         bin_width_ms(r.header_intervals));
      for (size_t b = 0; b < h.counts.size(); ++b) {
        if (h.counts[b] > 0) {
          hist.row({h.first_edge + (b + 0.5) * h.bin_width, static_cast<double>(h.counts[b]),
                    h.bin_width});
        }
      }
    }
    hist.close();
    if (r.velocity_vs_mocap) {
      DataFile vel(dir, data_name(i, "vel"));
      vel.comment("t_s vx vy vz (estimated body velocity, m/s)");
      for (size_t k = 0; k < r.velocity_vs_mocap->t_ns.size(); ++k) {
        const auto& v = r.velocity_vs_mocap->v_est[k];
        vel.row({rel_s(r.velocity_vs_mocap->t_ns[k], t0), v.x(), v.y(), v.z()});
      }
      vel.close();
    }
  }

  // Fig. 3: interval histogram, log y.
  {
    Figure f{"intervals", 1200, 700, kStyle};
    f.body +=
        "set title 'Inter-message interval distribution'\nset xlabel 'Δt (ms)'\n"
        "set ylabel 'count'\nset logscale y\nset yrange [0.8:*]\nset style fill solid 0.6 "
        "noborder\nplot ";
    bool first = true;
    for (size_t i = 0; i < ests.size(); ++i) {
      if (ests[i].header_intervals.count == 0) continue;
      char title[256];
      std::snprintf(title, sizeof(title), "%s (mean %.2f ms, σ %.2f ms, p99 %.2f ms)",
                    ests[i].label.c_str(), ests[i].header_intervals.mean_ms,
                    ests[i].header_intervals.std_ms, ests[i].header_intervals.p99_ms);
      f.body += std::string(first ? "" : ", \\\n     ") + "'" + data_name(i, "intervals") +
                "' using 1:2:3 with boxes lc rgb '" + color(i) + "' title " + quote_gp(title);
      first = false;
    }
    if (!first) figures.push_back(f);
  }
  // Trajectory overlays xy and xz.
  {
    Figure f{"trajectory", 1400, 650, kStyle};
    f.body += "set multiplot layout 1,2 title 'Trajectory (aligned to ground truth)'\n";
    const auto panel = [&](const char* title, int col_a, int col_b, const char* xl,
                           const char* yl) {
      f.body += std::string("set title '") + title + "'\nset xlabel '" + xl + "'\nset ylabel '" +
                yl + "'\nset size ratio -1\nplot 'gt_traj.dat' using " + std::to_string(col_a) +
                ":" + std::to_string(col_b) +
                " with lines lc rgb 'black' lw 2 title 'ground truth'";
      for (size_t i = 0; i < ests.size(); ++i) {
        f.body += ", \\\n     '" + data_name(i, "traj") + "' using " + std::to_string(col_a) + ":" +
                  std::to_string(col_b) + " with lines lc rgb '" + color(i) + "' lw 1.2 title " +
                  quote_gp(ests[i].label);
      }
      f.body += "\n";
    };
    panel("top view (x-y)", 2, 3, "x (m)", "y (m)");
    panel("side view (x-z)", 2, 4, "x (m)", "z (m)");
    f.body += "unset multiplot\n";
    figures.push_back(f);
  }
  // ATE over time.
  {
    Figure f{"ate_over_time", 1200, 600, kStyle};
    f.body +=
        "set title 'Absolute trajectory error'\nset xlabel 't (s)'\nset ylabel 'ATE (cm)'\nplot ";
    for (size_t i = 0; i < ests.size(); ++i) {
      f.body += std::string(i == 0 ? "" : ", \\\n     ") + "'" + data_name(i, "ate") +
                "' using 1:2 with lines lc rgb '" + color(i) + "' lw 1.2 title " +
                quote_gp(ests[i].label);
    }
    if (!ests.empty()) figures.push_back(f);
  }
  // Fig. 4: body velocity per axis.
  bool any_velocity = false;
  for (const auto& r : ests) any_velocity = any_velocity || r.velocity_vs_mocap.has_value();
  if (any_velocity) {
    Figure f{"velocity", 1400, 1000, kStyle};
    f.body += "set multiplot layout 3,1 title 'Body-frame linear velocity'\nset xlabel 't (s)'\n";
    const char* axes[3] = {"v_x", "v_y", "v_z"};
    for (int a = 0; a < 3; ++a) {
      f.body += std::string("set ylabel '") + axes[a] + " (m/s)'\nplot ";
      for (size_t i = 0; i < ests.size(); ++i) {
        if (!ests[i].velocity_vs_mocap) continue;
        f.body += '\'';
        f.body += data_name(i, "vel") + "' using 1:" + std::to_string(a + 2) +
                  " with lines lc rgb '" + color(i) + "' lw 1 title " + quote_gp(ests[i].label) +
                  ", \\\n     ";
      }
      if (!gt.velocity.empty()) {
        f.body += "'gt_vel_sim.dat' using 1:" + std::to_string(a + 2) +
                  " with lines lc rgb '#808080' dt 2 lw 1.5 title 'simulator truth', \\\n     ";
      }
      f.body += "'gt_vel.dat' using 1:" + std::to_string(a + 2) +
                " with lines lc rgb 'black' lw 1.5 title 'mocap (Savitzky-Golay)'\n";
    }
    f.body += "unset multiplot\n";
    figures.push_back(f);
  }
  // Fig. 5: position traces around each dropout.
  const size_t dropouts = ests.empty() ? 0 : ests.front().dropouts.size();
  for (size_t k = 0; k < dropouts; ++k) {
    const TimeWindow w = ests.front().dropouts[k].window;
    const int64_t from = w.start_ns - 2'000'000'000LL, to = w.end_ns + 3'000'000'000LL;
    const std::string gt_name = "dropout" + std::to_string(k) + "_gt.dat";
    DataFile g(dir, gt_name);
    g.comment("t_s x y z (ground truth around dropout " + std::to_string(k + 1) + ")");
    for (const auto& p : gt.poses) {
      if (p.t_ns >= from && p.t_ns <= to)
        g.row({rel_s(p.t_ns, t0), p.p_w_b.x(), p.p_w_b.y(), p.p_w_b.z()});
    }
    g.close();
    Figure f{"dropout" + std::to_string(k + 1), 1400, 1000, kStyle};
    char rect[256];
    std::snprintf(rect, sizeof(rect),
                  "set object 1 rect from %.6f, graph 0 to %.6f, graph 1 behind fc rgb '#c8c8c8' "
                  "fs solid 0.5 noborder\n",
                  rel_s(w.start_ns, t0), rel_s(w.end_ns, t0));
    f.body += std::string("set multiplot layout 3,1 title 'Position around LiDAR dropout ") +
              std::to_string(k + 1) + " (gray)'\nset xlabel 't (s)'\n" + rect;
    const char* names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      f.body += std::string("set ylabel '") + names[a] + " (m)'\nplot '" + gt_name +
                "' using 1:" + std::to_string(a + 2) +
                " with lines lc rgb 'black' lw 2 title 'ground truth'";
      for (size_t i = 0; i < ests.size(); ++i) {
        const std::string name =
            "dropout" + std::to_string(k) + "_est" + std::to_string(i) + ".dat";
        if (a == 0) {
          DataFile e(dir, name);
          e.comment("t_s x y z (aligned estimate " + ests[i].label + ")");
          for (const auto& p : ests[i].aligned) {
            if (p.t_ns >= from && p.t_ns <= to)
              e.row({rel_s(p.t_ns, t0), p.p_w_b.x(), p.p_w_b.y(), p.p_w_b.z()});
          }
          e.close();
        }
        f.body += ", \\\n     '" + name + "' using 1:" + std::to_string(a + 2) +
                  " with steps lc rgb '" + color(i) + "' lw 1.5 title " + quote_gp(ests[i].label);
      }
      f.body += "\n";
    }
    f.body += "unset multiplot\n";
    figures.push_back(f);
  }

  // Scripts: the body is emitted once per terminal (multiplot cannot be replotted).
  for (const Figure& f : figures) {
    const std::string script = dir + "/" + f.name + ".gp";
    std::ofstream gp(script);
    gp << "# " << f.name << ": generated by frlio eval; run `gnuplot " << f.name
       << ".gp` in this directory\n";
    for (bool svg : {false, true}) {
      gp << terminal_block(f, svg) << "reset session\n" << f.body << "\nunset output\n";
    }
    gp.close();
    if (!gp) throw std::runtime_error(script + ": write failed");
    out.scripts.push_back(script);
  }
  if (!options.run_gnuplot) return out;
  const std::string probe = "command -v " + quote_shell(options.gnuplot) + " >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) {
    out.warnings.push_back("gnuplot ('" + options.gnuplot +
                           "') not found: wrote plot data and scripts only");
    return out;
  }
  out.gnuplot_ran = true;
  for (const Figure& f : figures) {
    const std::string cmd = "cd " + quote_shell(dir) + " && " + quote_shell(options.gnuplot) + " " +
                            quote_shell(f.name + ".gp") + " > " + quote_shell(f.name + ".log") +
                            " 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      out.warnings.push_back("gnuplot failed on " + f.name + ".gp (see " + dir + "/" + f.name +
                             ".log)");
      continue;
    }
    std::filesystem::remove(dir + "/" + f.name + ".log");
    for (const char* ext : {".png", ".svg"}) {
      const std::string image = dir + "/" + f.name + ext;
      if (std::filesystem::exists(image)) out.images.push_back(image);
    }
  }
  return out;
}

}  // namespace frlio::eval
