// Dropout drift and re-convergence (see dropout.hpp).
#include "eval/dropout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "eval/association.hpp"

namespace frlio::eval {
namespace {

// Latest estimate with stamp ≤ t, or nullptr.
const PoseSample* held(std::span<const PoseSample> est, int64_t t) {
  const auto it = std::upper_bound(est.begin(), est.end(), t,
                                   [](int64_t q, const PoseSample& s) { return q < s.t_ns; });
  return it == est.begin() ? nullptr : &*(it - 1);
}

// Distinct anchor stamps > `after_ns` among the outputs stamped up to `until_ns`; nullopt when the
// corrections do not reach `until_ns`. Stamps from CSV text carry ~0.3 µs of rounding at epoch
// 2023, hence the tolerances (outputs and scans are ms apart).
std::optional<int> corrections_since(std::span<const CorrectionSample> corrections,
                                     int64_t after_ns, int64_t until_ns) {
  constexpr int64_t kStampTolerance_ns = 10'000;
  const auto last =
      std::upper_bound(corrections.begin(), corrections.end(), until_ns + kStampTolerance_ns,
                       [](int64_t t, const CorrectionSample& c) { return t < c.t_ns; });
  if (last == corrections.begin() || (last - 1)->t_ns < until_ns - kStampTolerance_ns)
    return std::nullopt;
  int count = 0;
  std::optional<int64_t> previous;
  for (auto it = corrections.begin(); it != last; ++it) {
    if (it->anchor_t_ns <= after_ns + kStampTolerance_ns) continue;
    if (!previous || std::llabs(it->anchor_t_ns - *previous) > kStampTolerance_ns) ++count;
    previous = it->anchor_t_ns;
  }
  return count;
}

}  // namespace

void DropoutOptions::validate() const {
  if (window.end_ns < window.start_ns)
    throw std::invalid_argument("dropout window ends before it starts");
  if (!(pre_window_s > 0)) throw std::invalid_argument("dropout.pre_window_s must be > 0");
  if (!(reconverge_factor > 0))
    throw std::invalid_argument("dropout.reconverge_factor must be > 0");
}

DropoutResult analyze_dropout(std::span<const PoseSample> est_aligned,
                              std::span<const PoseSample> gt, const DropoutOptions& options,
                              std::span<const CorrectionSample> corrections) {
  options.validate();
  DropoutResult out;
  out.window = options.window;
  const int64_t start = options.window.start_ns, end = options.window.end_ns;
  // Errors at arbitrary t: held estimate vs interpolated ground truth (gap check disabled: the gt
  // is dense by assumption; a gap only makes the error at its interior approximate).
  const auto error_at = [&](int64_t t) -> std::optional<Eigen::Vector3d> {
    const PoseSample* e = held(est_aligned, t);
    const auto g = interpolate_pose(gt, t, std::numeric_limits<int64_t>::max());
    if (e == nullptr || !g) return std::nullopt;
    return (e->p_w_b - g->p_w_b).eval();
  };
  const auto e_start = error_at(start);
  const auto e_end = error_at(end);
  if (!e_start || !e_end) {
    out.problem = "no estimate or ground truth at the window start/end";
    return out;
  }
  out.valid = true;
  out.error_at_start_m = e_start->norm();
  out.error_at_end_m = e_end->norm();
  out.drift_m = out.error_at_end_m - out.error_at_start_m;
  out.drift_vector_m = *e_end - *e_start;
  out.max_error_in_window_m = std::max(out.error_at_start_m, out.error_at_end_m);
  const auto pre_ns = static_cast<int64_t>(std::llround(options.pre_window_s * 1e9));
  const int64_t trace_from = start - 2'000'000'000LL, trace_to = end + 3'000'000'000LL;
  for (const PoseSample& g : gt) {
    if (g.t_ns > trace_to) break;
    const PoseSample* e = held(est_aligned, g.t_ns);
    if (e == nullptr) continue;
    const double err = (e->p_w_b - g.p_w_b).norm();
    if (g.t_ns >= trace_from) {
      out.t_ns.push_back(g.t_ns);
      out.error_m.push_back(err);
    }
    if (g.t_ns >= start && g.t_ns <= end) {
      out.max_error_in_window_m = std::max(out.max_error_in_window_m, err);
    }
  }
  // The pre-dropout level and the re-convergence use the errors at the estimate's own stamps: the
  // held error adds the motion between outputs (8.8 cm RMS for a 10 Hz output against 1.3 cm at
  // 200 Hz on the demo flight), which made a 10 Hz output look re-converged at once.
  const auto own_error = [&](const PoseSample& e) -> std::optional<double> {
    const auto g = interpolate_pose(gt, e.t_ns, std::numeric_limits<int64_t>::max());
    if (!g) return std::nullopt;
    return (e.p_w_b - g->p_w_b).norm();
  };
  double pre_sum_sq = 0;
  size_t pre_count = 0;
  for (const PoseSample& e : est_aligned) {
    if (e.t_ns < start - pre_ns) continue;
    if (e.t_ns >= start) break;
    if (const auto err = own_error(e)) {
      pre_sum_sq += *err * *err;
      ++pre_count;
    }
  }
  if (pre_count == 0) {
    out.problem = "no estimate in the pre-dropout window";
    return out;
  }
  out.pre_level_m = std::sqrt(pre_sum_sq / static_cast<double>(pre_count));
  const auto first_after =
      std::lower_bound(est_aligned.begin(), est_aligned.end(), end,
                       [](const PoseSample& s, int64_t t) { return s.t_ns < t; });
  for (auto it = first_after; it != est_aligned.end(); ++it) {
    const auto err = own_error(*it);
    if (err && *err <= options.reconverge_factor * out.pre_level_m) {
      out.reconverge_s = static_cast<double>(it->t_ns - end) * 1e-9;
      out.reconverge_corrections = corrections_since(corrections, end, it->t_ns);
      break;
    }
  }
  return out;
}

}  // namespace frlio::eval
