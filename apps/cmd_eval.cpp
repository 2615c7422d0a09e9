// `frlio eval`: estimated trajectories vs ground truth with the paper's protocol (docs/eval.md).
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "eval/inputs.hpp"
#include "eval/report.hpp"

namespace frlio::apps {
namespace {

struct EvalArgs {
  std::vector<std::string> est, labels, est_topics, est_vel;
  std::string gt, gt_topic, gt_vel, out;
  std::string align = "onset";
  double align_window_s = 5.0;
  double onset_speed_mps = 0.1, onset_sustain_s = 0.3;
  double max_gap_s = 0.1, time_offset_s = 0.0;
  std::string extrinsic;
  std::vector<double> rpe_deltas_s;
  double rpe_tolerance_s = -1.0;
  bool rpe_all_pairs = false;
  int savgol_window = 21, savgol_order = 3;
  std::vector<std::string> dropouts;
  bool absolute_time = false;
  double dropout_pre_s = 1.0, dropout_factor = 2.0;
  bool no_plots = false;
  std::string gnuplot = "gnuplot";
};

int64_t to_ns(double seconds) {
  return static_cast<int64_t>(std::llround(seconds * 1e9));
}

// Per-estimate option given once (applies to all) or once per --est.
std::string nth(const std::vector<std::string>& values, size_t i, const char* name, size_t count) {
  if (values.empty()) return {};
  if (values.size() == 1 && count > 1 && std::string(name) == "--est-topic") return values[0];
  if (values.size() != count) {
    throw std::invalid_argument(std::string(name) + " given " + std::to_string(values.size()) +
                                " times for " + std::to_string(count) + " --est");
  }
  return values[i];
}

Eigen::Isometry3d parse_extrinsic(const std::string& text) {
  std::istringstream in(text);
  double v[7];
  for (double& x : v) {
    if (!(in >> x)) {
      throw std::invalid_argument(
          "--extrinsic needs 7 numbers 'x y z qx qy qz qw' (T_est_gt), got '" + text + "'");
    }
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-9)) throw std::invalid_argument("--extrinsic quaternion has zero norm");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

eval::TimeWindow parse_window(const std::string& text, int64_t base_ns) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos)
    throw std::invalid_argument("--dropout wants START:END, got '" + text + "'");
  double a = 0, b = 0;
  try {
    a = std::stod(text.substr(0, colon));
    b = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--dropout wants START:END in seconds, got '" + text + "'");
  }
  if (!(b >= a)) throw std::invalid_argument("--dropout end before start in '" + text + "'");
  return {base_ns + to_ns(a), base_ns + to_ns(b)};
}

int run_eval(const EvalArgs& args) {
  if (!args.labels.empty() && args.labels.size() != args.est.size()) {
    throw std::invalid_argument("--label given " + std::to_string(args.labels.size()) +
                                " times for " + std::to_string(args.est.size()) + " --est");
  }
  eval::GroundTruthSource gt_source{args.gt, args.gt_topic, args.gt_vel};
  const eval::GroundTruth gt = eval::load_ground_truth(gt_source);
  std::vector<eval::Estimate> estimates;
  for (size_t i = 0; i < args.est.size(); ++i) {
    eval::EstimateSource source;
    source.path = args.est[i];
    source.label = args.labels.empty() ? "" : args.labels[i];
    source.topic = nth(args.est_topics, i, "--est-topic", args.est.size());
    source.velocity_csv = nth(args.est_vel, i, "--est-vel", args.est.size());
    estimates.push_back(eval::load_estimate(source));
  }

  eval::EvalConfig config;
  config.association.max_gap_ns = to_ns(args.max_gap_s);
  config.association.time_offset_ns = to_ns(args.time_offset_s);
  if (!args.extrinsic.empty()) config.association.T_est_gt = parse_extrinsic(args.extrinsic);
  config.align = eval::parse_align_mode(args.align);
  config.align_window_s = args.align_window_s;
  config.onset.speed_threshold_mps = args.onset_speed_mps;
  config.onset.sustain_s = args.onset_sustain_s;
  if (!args.rpe_deltas_s.empty()) config.rpe_deltas_s = args.rpe_deltas_s;
  config.rpe_tolerance_s = args.rpe_tolerance_s;
  config.rpe_all_pairs = args.rpe_all_pairs;
  config.savgol.window = args.savgol_window;
  config.savgol.order = args.savgol_order;
  config.savgol.max_gap_ns = to_ns(args.max_gap_s);
  const int64_t base_ns = args.absolute_time || gt.poses.empty() ? 0 : gt.poses.front().t_ns;
  for (const auto& text : args.dropouts) {
    eval::DropoutOptions d;
    d.window = parse_window(text, base_ns);
    d.pre_window_s = args.dropout_pre_s;
    d.reconverge_factor = args.dropout_factor;
    config.dropouts.push_back(d);
  }

  eval::OutputOptions output;
  output.dir = args.out;
  output.plots = !args.no_plots;
  output.plot.gnuplot = args.gnuplot;
  eval::WrittenOutputs written;
  const eval::EvalReport report = eval::evaluate_and_write(gt, estimates, config, output, &written);
  std::printf("%s\n", eval::to_markdown(report).c_str());
  std::printf("wrote %s\n      %s\n", written.json_path.c_str(), written.markdown_path.c_str());
  if (output.plots) {
    std::printf("      %zu plot scripts, %zu images in %s%s\n", written.plots.scripts.size(),
                written.plots.images.size(), args.out.c_str(),
                written.plots.gnuplot_ran ? "" : " (gnuplot not run)");
  }
  for (const auto& w : written.plots.warnings)
    std::fprintf(stderr, "frlio eval: warning: %s\n", w.c_str());
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate estimated trajectories against ground truth (paper §6 protocol): ATE/RPE after "
      "SE(3) alignment over the first 5 s of motion, body velocity vs mocap/simulator, message "
      "intervals, dropout drift. Prints the table; writes report.json, report.md and plots.");
  cmd->add_option("--est", args->est, "Estimate: TUM file or bag (repeat for several)")->required();
  cmd->add_option("--label", args->labels, "Label per --est (same order)");
  cmd->add_option("--est-topic", args->est_topics,
                  "Bag topic per --est (Odometry/PoseStamped/Path; one value applies to all)");
  cmd->add_option("--est-vel", args->est_vel,
                  "Velocity CSV per --est: t, vx, vy, vz [, vx_raw, vy_raw, vz_raw] [, recv_t]");
  cmd->add_option("--gt", args->gt, "Ground truth: TUM file or bag (mocap PoseStamped)")
      ->required();
  cmd->add_option("--gt-topic", args->gt_topic, "Ground-truth bag topic");
  cmd->add_option("--gt-vel", args->gt_vel, "Simulator ground-truth velocity CSV (docs/eval.md)");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--align", args->align, "Alignment: onset | whole | none")
      ->capture_default_str()
      ->check(CLI::IsMember({"onset", "whole", "none"}));
  cmd->add_option("--align-window", args->align_window_s, "Onset alignment window (s)")
      ->capture_default_str();
  cmd->add_option("--onset-speed", args->onset_speed_mps, "Motion-onset GT speed threshold (m/s)")
      ->capture_default_str();
  cmd->add_option("--onset-sustain", args->onset_sustain_s, "Motion-onset sustain time (s)")
      ->capture_default_str();
  cmd->add_option("--max-gap", args->max_gap_s,
                  "Largest ground-truth gap to interpolate across (s)")
      ->capture_default_str();
  cmd->add_option("--time-offset", args->time_offset_s, "Added to estimate stamps (s)")
      ->capture_default_str();
  cmd->add_option("--extrinsic", args->extrinsic,
                  "T_est_gt 'x y z qx qy qz qw': pose of the gt body in the estimate frame");
  cmd->add_option("--rpe-delta", args->rpe_deltas_s, "RPE Δ in seconds (repeatable; default 1)");
  cmd->add_option("--rpe-tolerance", args->rpe_tolerance_s,
                  "RPE pair tolerance (s; default: half the median sample interval)");
  cmd->add_flag("--rpe-all-pairs", args->rpe_all_pairs, "RPE over all pairs (evo --all_pairs)");
  cmd->add_option("--savgol-window", args->savgol_window, "Savitzky-Golay taps")
      ->capture_default_str();
  cmd->add_option("--savgol-order", args->savgol_order, "Savitzky-Golay order")
      ->capture_default_str();
  cmd->add_option("--dropout", args->dropouts,
                  "Dropout window START:END in seconds after the first gt pose (repeatable)");
  cmd->add_flag("--absolute-time", args->absolute_time, "--dropout times are absolute stamps");
  cmd->add_option("--dropout-pre", args->dropout_pre_s, "Pre-dropout level window (s)")
      ->capture_default_str();
  cmd->add_option("--dropout-factor", args->dropout_factor,
                  "Re-converged at factor x pre-dropout error")
      ->capture_default_str();
  cmd->add_flag("--no-plots", args->no_plots, "Skip plot data, scripts and gnuplot");
  cmd->add_option("--gnuplot", args->gnuplot, "gnuplot executable")->capture_default_str();
  cmd->callback([args, &status]() {
    try {
      status.exit_code = run_eval(*args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "frlio eval: error: %s\n", e.what());
      status.exit_code = 1;
    }
  });
}

}  // namespace frlio::apps
