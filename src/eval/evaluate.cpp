// The evaluation protocol: associate, align, then every metric (see evaluate.hpp, docs/eval.md).
#include "eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace frlio::eval {
namespace {

// Below this second principal spread of the onset window's ground truth the fitted rotation is
// flagged: 1 cm of error then tilts it by ~0.1 rad / √n, and correlated error by more.
constexpr double kMinAlignmentSpread_m = 0.1;

std::string seconds(int64_t t_ns) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", static_cast<double>(t_ns) * 1e-9);
  return buffer;
}

// `mode` rather than config.align: the onset report also computes the whole-flight reference.
AlignmentInfo compute_alignment(const Association& a, const EvalConfig& config, AlignMode mode,
                                const MotionOnset& onset, std::vector<std::string>& warnings) {
  AlignmentInfo info;
  info.mode = mode;
  if (mode == AlignMode::kNone || a.est.empty()) {
    info.transform.well_conditioned = true;
    return info;
  }
  info.window = {a.est.front().t_ns, a.est.back().t_ns};
  if (mode == AlignMode::kOnsetWindow) {
    if (onset.found) {
      info.window.start_ns = onset.t_ns;
    } else {
      warnings.push_back("no motion onset in the ground truth: aligning over the first " +
                         std::to_string(config.align_window_s) + " s of the overlap instead");
    }
    info.window.end_ns =
        info.window.start_ns + static_cast<int64_t>(std::llround(config.align_window_s * 1e9));
  }
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t k = 0; k < a.est.size(); ++k) {
    if (a.est[k].t_ns < info.window.start_ns || a.est[k].t_ns > info.window.end_ns) continue;
    src.push_back(a.est[k].p_w_b);
    dst.push_back(a.gt[k].p_w_b);
  }
  info.transform = align_rigid(src, dst);
  if (mode == AlignMode::kOnsetWindow && info.transform.well_conditioned &&
      info.transform.dst_spread_m(1) < kMinAlignmentSpread_m) {
    char spread[96];
    std::snprintf(spread, sizeof(spread), "%.3f m RMS across its second principal axis",
                  info.transform.dst_spread_m(1));
    warnings.push_back("alignment window [" + seconds(info.window.start_ns) + ", " +
                       seconds(info.window.end_ns) + "] s: the ground truth spans only " + spread +
                       ", so the fitted rotation is poorly determined; the ATE rotation error, "
                       "and the translation error far from the window, carry its error");
  }
  if (!info.transform.well_conditioned) {
    warnings.push_back("alignment over [" + seconds(info.window.start_ns) + ", " +
                       seconds(info.window.end_ns) + "] s with " + std::to_string(src.size()) +
                       " pairs: " + info.transform.problem);
    if (src.empty()) info.transform = RigidAlignment{};
  }
  return info;
}

}  // namespace

void EvalConfig::validate() const {
  association.validate();
  onset.validate();
  savgol.validate();
  if (!(align_window_s > 0)) throw std::invalid_argument("align_window_s must be > 0");
  for (double d : rpe_deltas_s) {
    if (!(d > 0)) throw std::invalid_argument("rpe_deltas_s entries must be > 0");
  }
  for (const auto& d : dropouts) d.validate();
}

EvalReport evaluate(const GroundTruth& gt, std::span<const Estimate> estimates,
                    const EvalConfig& config) {
  config.validate();
  for (size_t k = 1; k < gt.poses.size(); ++k) {
    if (gt.poses[k].t_ns <= gt.poses[k - 1].t_ns) {
      throw std::invalid_argument("evaluate: ground-truth stamps not increasing at index " +
                                  std::to_string(k));
    }
  }
  EvalReport report;
  report.gt_poses = gt.poses.size();
  if (gt.poses.empty()) {
    report.warnings.push_back("ground truth is empty");
  } else {
    report.gt_span = {gt.poses.front().t_ns, gt.poses.back().t_ns};
  }
  report.gt_body_velocity = mocap_body_velocity(gt.poses, config.savgol);
  std::vector<int64_t> t(gt.poses.size());
  std::vector<double> speed(gt.poses.size());
  for (size_t k = 0; k < gt.poses.size(); ++k) {
    t[k] = gt.poses[k].t_ns;
    speed[k] = report.gt_body_velocity[k].v_b.norm();  // |R v| = |v|
  }
  report.onset = detect_motion_onset(t, speed, config.onset);

  for (const Estimate& est : estimates) {
    EstimateResult r;
    r.label = est.label;
    r.poses = est.poses.size();
    r.warnings = est.warnings;
    const Association a = associate(est.poses, gt.poses, config.association);
    r.associated = a.est.size();
    r.dropped_outside = a.dropped_outside;
    r.dropped_gap = a.dropped_gap;
    if (a.est.empty()) {
      r.warnings.push_back("no estimate pose overlaps the ground truth in time");
    }
    r.alignment = compute_alignment(a, config, config.align, report.onset, r.warnings);
    const Eigen::Matrix3d& R = r.alignment.transform.R;
    const Eigen::Vector3d& tr = r.alignment.transform.t;
    const std::vector<PoseSample> aligned_pairs = transform_poses(a.est, R, tr);
    r.ate = compute_ate(aligned_pairs, a.gt);
    r.tilt_deg = compute_tilt_deg(a.est, a.gt);
    if (config.align == AlignMode::kOnsetWindow) {
      std::vector<std::string> reference_warnings;  // the reported alignment's say already
      const RigidAlignment whole =
          compute_alignment(a, config, AlignMode::kWhole, report.onset, reference_warnings)
              .transform;
      if (whole.well_conditioned && whole.count >= 3) {
        r.ate_rmse_whole_alignment_m =
            compute_ate(transform_poses(a.est, whole.R, whole.t), a.gt).translation_m.rmse;
      }
    }
    for (double delta : config.rpe_deltas_s) {
      r.rpe.push_back(
          compute_rpe(aligned_pairs, a.gt, {delta, config.rpe_tolerance_s, config.rpe_all_pairs}));
    }
    // Aligned full trajectory (extrinsic + offset applied as in the association) for plots and
    // dropout analysis, where unmatched stamps matter too.
    std::vector<PoseSample> shifted = est.poses;
    for (auto& p : shifted) {
      p.t_ns += config.association.time_offset_ns;
      if (config.association.T_est_gt) p = apply_extrinsic(p, *config.association.T_est_gt);
    }
    r.aligned = transform_poses(shifted, R, tr);

    const int64_t offset = config.association.time_offset_ns;
    const int64_t gap = config.association.max_gap_ns;
    if (!est.velocity.empty()) {
      r.velocity_vs_mocap =
          compare_velocity(est.velocity, report.gt_body_velocity, offset, gap, "mocap-savgol");
      if (!gt.velocity.empty()) {
        std::vector<VelocitySample> truth(gt.velocity.size());
        for (size_t k = 0; k < truth.size(); ++k)
          truth[k] = {gt.velocity[k].t_ns, gt.velocity[k].v_b};
        r.velocity_vs_sim = compare_velocity(est.velocity, truth, offset, gap, "simulator");
      }
      if (!est.velocity_raw.empty()) r.filter_noise = filter_noise(est.velocity, est.velocity_raw);
      if (config.association.T_est_gt && !config.association.T_est_gt->translation().isZero()) {
        r.warnings.push_back(
            "velocity is compared in the estimate body frame without the lever-arm "
            "term ω × r of the extrinsic translation");
      }
    }
    if (!est.header_stamps_ns.empty()) {
      r.header_intervals = compute_interval_stats(est.header_stamps_ns);
    } else {
      std::vector<int64_t> stamps(est.poses.size());
      for (size_t k = 0; k < stamps.size(); ++k) stamps[k] = est.poses[k].t_ns;
      r.header_intervals = compute_interval_stats(stamps);
    }
    if (!est.receive_stamps_ns.empty())
      r.receive_intervals = compute_interval_stats(est.receive_stamps_ns);
    std::vector<CorrectionSample> corrections = est.corrections;
    std::stable_sort(corrections.begin(), corrections.end(),
                     [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
    for (const DropoutOptions& d : config.dropouts) {
      r.dropouts.push_back(analyze_dropout(r.aligned, gt.poses, d, corrections));
      if (!r.dropouts.back().problem.empty()) {
        r.warnings.push_back("dropout [" + seconds(d.window.start_ns) + ", " +
                             seconds(d.window.end_ns) + "]: " + r.dropouts.back().problem);
      }
    }
    report.estimates.push_back(std::move(r));
  }
  return report;
}

}  // namespace frlio::eval
